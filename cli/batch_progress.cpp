#include "batch_progress.hpp"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace cli {

BatchProgress::BatchProgress(Format f, std::uint64_t total)
    : format_(f), total_(total), start_(std::chrono::steady_clock::now()), last_text_(start_) {}

double BatchProgress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void BatchProgress::print_text() const {
  const double t = elapsed();
  std::fprintf(stderr, "magcal batch: %llu/%llu done, %llu failed, %llu low grade, %llu skipped, %.1f units/s\n",
               static_cast<unsigned long long>(done_), static_cast<unsigned long long>(total_),
               static_cast<unsigned long long>(failed_), static_cast<unsigned long long>(low_grade_),
               static_cast<unsigned long long>(skipped_), t > 0 ? done_ / t : 0.0);
}

void BatchProgress::unit_done(const std::string& unit, const std::string& status) {
  ++done_;
  if (status == "failed") ++failed_;
  else if (status == "skipped") ++skipped_;
  else if (status == "low_grade") ++low_grade_;
  if (format_ == Format::text) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_text_ >= std::chrono::seconds(1) || done_ == total_) {
      last_text_ = now;
      print_text();
    }
  } else if (format_ == Format::jsonl) {
    const double t = elapsed();
    nlohmann::ordered_json o;
    o["event"] = "unit";
    o["unit"] = unit;
    o["status"] = status;
    o["done"] = done_;
    o["total"] = total_;
    o["failed"] = failed_;
    o["low_grade"] = low_grade_;
    o["skipped"] = skipped_;
    o["units_per_s"] = t > 0 ? done_ / t : 0.0;
    std::fprintf(stderr, "%s\n", o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace).c_str());
  }
}

void BatchProgress::finish() {
  if (format_ == Format::jsonl) {
    const double t = elapsed();
    nlohmann::ordered_json o;
    o["event"] = "end";
    o["done"] = done_;
    o["total"] = total_;
    o["failed"] = failed_;
    o["low_grade"] = low_grade_;
    o["skipped"] = skipped_;
    o["seconds"] = t;
    o["units_per_s"] = t > 0 ? done_ / t : 0.0;
    std::fprintf(stderr, "%s\n", o.dump().c_str());
  } else if (format_ == Format::text && done_ != total_) {
    print_text();
  }
}

}  // namespace cli
