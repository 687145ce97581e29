#include <gtest/gtest.h>

#include <set>
#include <string>

#include "figure_spec/colormaps.h"
#include "figure_spec/figure_formats.h"

namespace atlas {
namespace {

TEST(FigureSpec, EachColormapNameIsItsOwnAndParsesBackToItsId) {
  // The config matches a name exactly: two maps of one name, or a name that
  // parses to another map, would draw a layer in a map it did not ask for.
  std::set<std::string_view> names;
  for (const ColormapEntry& entry : kColormaps) {
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name;
    EXPECT_EQ(ParseColormapName(entry.name), entry.id) << entry.name;
    EXPECT_EQ(ColormapName(entry.id), entry.name);
  }
  EXPECT_EQ(ColormapNames().size(), kColormaps.size());
  EXPECT_EQ(ParseColormapName("Viridis"), std::nullopt);  // names are case-sensitive
  EXPECT_EQ(ParseColormapName(""), std::nullopt);
}

TEST(FigureSpec, EachFormatNameIsALowerCaseExtensionOfItsOwn) {
  // A figure's format is read off its path's extension, lower-cased
  // (draw/figure_file.h): a name with a dot, an upper-case letter or shared
  // by two formats could never be chosen.
  std::set<std::string_view> names;
  for (const FigureFormatEntry& entry : kFigureFormats) {
    EXPECT_TRUE(names.insert(entry.name).second) << entry.name;
    EXPECT_FALSE(entry.name.empty());
    for (char c : entry.name) EXPECT_TRUE(c >= 'a' && c <= 'z') << entry.name;
    EXPECT_EQ(ParseFigureFormat(entry.name), entry.id) << entry.name;
    EXPECT_EQ(FigureFormatName(entry.id), entry.name);
  }
  EXPECT_EQ(FigureFormatNames().size(), kFigureFormats.size());
  EXPECT_EQ(ParseFigureFormat("PNG"), std::nullopt);   // the caller lower-cases an extension
  EXPECT_EQ(ParseFigureFormat(".png"), std::nullopt);  // without the dot
}

TEST(FigureSpec, TheExtensionListReadsAsASentence) {
  // Three formats: commas between the first ones, "or" before the last, as
  // the messages and help texts print it.
  EXPECT_EQ(FigureExtensionList(), ".png, .pdf or .svg");
}

}  // namespace
}  // namespace atlas
