#include "report_text.hpp"

#include "magcal/report_text.hpp"

namespace cli {

void print_report(std::FILE* out, const std::string& source, const magcal::CalibrationReport& r) {
  std::fprintf(out, "magcal calibration of %s\n", source == "-" ? "<stdin>" : source.c_str());
  const std::string text = magcal::report_text(r);
  std::fwrite(text.data(), 1, text.size(), out);
}

}  // namespace cli
