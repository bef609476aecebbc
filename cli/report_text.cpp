#include "report_text.hpp"

#include "magcal/report_text.hpp"

namespace cli {

void print_report(std::FILE* out, const std::string& source, const magcal::CalibrationReport& r) {
  const std::string text = magcal::report_text(r, source);
  std::fwrite(text.data(), 1, text.size(), out);
}

}  // namespace cli
