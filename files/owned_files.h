// The rules for every file the program touches, in one place, so that no
// command deletes, overwrites or writes through a file it did not create,
// and none blocks on, or reads without bound from, a special file.
//
// Temporaries. Every file written atomically is first written beside its
// target under TemporaryPathFor(target): ".atlas-tmp.<pid>.<serial>.<name>",
// a marker no user's file carries. IsTemporaryName recognises that pattern
// and nothing else; a name without it (notes.tmp.txt, .photo.png.ABC123) is
// someone else's and is never deleted.
//
//   const std::filesystem::path temporary = atlas::TemporaryPathFor("out/atlas.csv");
//   // … write, fsync, rename(temporary, "out/atlas.csv")
//   for (const auto& entry : std::filesystem::directory_iterator("out")) {
//     if (atlas::IsTemporaryName(entry.path().filename().string())) {}  // ours: stale
//   }
//
// Reading. InputFile opens with O_NONBLOCK (a FIFO cannot hang the open),
// requires fstat to show a regular file (not a FIFO, device, socket or
// directory, also behind a symbolic link), and reads at most what the
// caller's format implies (a file growing while read is cut off there):
//
//   std::string text, error;
//   const std::size_t max_bytes = 1 << 20;  // kMaxManifestBytes (sweep/results/result.h)
//   if (!atlas::ReadRegularFile("out/manifest.json", max_bytes, &text, &error)) return;
//
// Writing. Every directory a command writes into (DIR, DIR/tiles,
// DIR/panels) goes through MakeOwnDirectory: created if missing, refused if
// it is a symbolic link (the files would land in another directory) or not
// a directory. Every writer that renames a file into place then calls
// SyncDirectory on its directory, which makes the rename durable.
#ifndef ATLAS_FILES_OWNED_FILES_H_
#define ATLAS_FILES_OWNED_FILES_H_

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace atlas {

// The marker that begins the name of every temporary this program writes.
inline constexpr std::string_view kTemporaryMarker = ".atlas-tmp.";

// A fresh temporary beside `target` (same directory), unique among the
// threads and processes writing there: ".atlas-tmp.<pid>.<serial>.<name>".
std::filesystem::path TemporaryPathFor(const std::filesystem::path& target);

// True exactly for the names TemporaryPathFor makes: the marker, a pid, a
// serial (decimal digits each), a dot and a non-empty final name.
bool IsTemporaryName(std::string_view name);

// A file opened to be read under the rules above; closed on destruction.
class InputFile {
 public:
  InputFile() = default;
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  // Opens `path`; false with one line "PATH: why" (missing, not a regular
  // file, …). missing() then says whether it simply does not exist.
  bool Open(const std::string& path, std::string* error);
  bool missing() const { return missing_; }
  // Its size when it was opened (fstat).
  std::uint64_t size() const { return size_; }

  // The whole file, if it holds at most `max_bytes` (checked before reading
  // and again while reading); else false naming the size and the bound.
  bool ReadAll(std::uint64_t max_bytes, std::string* bytes, std::string* error);
  // Up to `capacity` more bytes into `buffer`; *got = 0 at the end.
  bool ReadSome(char* buffer, std::size_t capacity, std::size_t* got, std::string* error);

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  bool missing_ = false;
};

// InputFile::Open and ReadAll in one call.
bool ReadRegularFile(const std::string& path, std::uint64_t max_bytes, std::string* bytes,
                     std::string* error);

// True when `path` can be opened as a regular file to be read (for readers
// that open by name themselves, such as netCDF's); else false with why.
bool IsReadableRegularFile(const std::string& path, std::string* error);

// Creates `dir` (and its parents) if it is missing. Throws
// std::runtime_error naming `dir` if it is a symbolic link or exists and
// is not a directory, or cannot be created.
void MakeOwnDirectory(const std::filesystem::path& dir);

// Empty when `dir` is absent or a directory that is not a symbolic link;
// else one sentence saying why nothing may be written into it.
std::string WhyNotOwnDirectory(const std::filesystem::path& dir);

// The directory that holds `path`: its parent, or "." for a bare name.
std::filesystem::path DirectoryOf(const std::filesystem::path& path);

// fsync of the directory `dir` itself, after a rename into it: only then
// does the rename survive a crash. Best effort: a directory that cannot be
// opened is left as it is (the rename itself has happened).
void SyncDirectory(const std::filesystem::path& dir);

}  // namespace atlas

#endif  // ATLAS_FILES_OWNED_FILES_H_
