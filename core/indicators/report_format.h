// printf into a std::string: the text of the library's result summaries
// (BriefReport() / FullReport() of OrbitAnalysis, ControlBenchmark, …).
//
//   std::string out;
//   atlas::AppendFormat(&out, "mle % .6e\n", report.mle);
#ifndef ATLAS_CORE_REPORT_FORMAT_H_
#define ATLAS_CORE_REPORT_FORMAT_H_

#include <string>

namespace atlas {

// Appends the formatted text (at most 1023 bytes; longer text is cut).
[[gnu::format(printf, 2, 3)]] void AppendFormat(std::string* out, const char* format, ...);

}  // namespace atlas

#endif  // ATLAS_CORE_REPORT_FORMAT_H_
