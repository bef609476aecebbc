// Which field is x, y, the azimuth, the time and the reference: chosen by name or index,
// else the default names of a header (or of raw / key-value fields), else
// the position in a header-less line.
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <string>

#include "parse/stream_parser_impl.hpp"
#include "parse/stream_parser_text.hpp"

namespace magcal {
namespace {

// The default column names, in order of preference.
const char* const kXNames[] = {"x", "mag_x", "mx", "magx", "hx", "mag.x", "bx"};
const char* const kYNames[] = {"y", "mag_y", "my", "magy", "hy", "mag.y", "by"};
const char* const kAzimuthNames[] = {"azimuth_deg", "azimuth", "az", "heading_deg", "heading"};
const char* const kTimeNames[] = {"t_s", "t", "time", "timestamp", "time_s"};

// The index of the first name (case-blind) that is one of `wanted`, trying
// them in order; -1 for none.
int find_name(const std::vector<std::string>& names, std::initializer_list<const char*> wanted) {
  for (const char* w : wanted)
    for (std::size_t i = 0; i < names.size(); ++i)
      if (detail::equal_ignoring_case(names[i], w, std::strlen(w))) return static_cast<int>(i);
  return -1;
}

}  // namespace

// Columns from a header's names (or explicit indexes); x and y must be found.
bool StreamParser::Impl::resolve_header(Layout& l) {
  auto named = [&](const ColumnRef& ref, int* col, const char* what) -> bool {
    if (!ref.name.empty()) {
      *col = find_name(l.names, {ref.name.c_str()});
      if (*col < 0) {
        std::string all;
        for (auto& s : l.names) all += (all.empty() ? "" : ", ") + s;
        reject_missing_column(std::string("no column named '") + ref.name + "' (" + what + "); columns: " + all);
        return false;
      }
    } else if (ref.index >= 0) {
      *col = ref.index;
    }
    return true;
  };
  if (!named(opt_.x, &l.x, "x") || !named(opt_.y, &l.y, "y") || !named(opt_.azimuth, &l.az, "azimuth") ||
      !named(opt_.time, &l.t, "time") || !named(opt_.reference, &l.ref, "reference"))
    return false;
  auto defaults = [&](const ColumnRef& ref, int* col, const char* const* names, std::size_t k) {
    if (ref.set()) return;
    for (std::size_t j = 0; j < k && *col < 0; ++j) *col = find_name(l.names, {names[j]});
  };
  defaults(opt_.x, &l.x, kXNames, std::size(kXNames));
  defaults(opt_.y, &l.y, kYNames, std::size(kYNames));
  defaults(opt_.azimuth, &l.az, kAzimuthNames, std::size(kAzimuthNames));
  // "az" beside "ax" and "ay" is an accelerometer's z, not an azimuth (an
  // IMU log's ax,ay,az,mx,my,mz): taken for one, every sample's g reading
  // became its heading.
  if (!opt_.azimuth.set() && l.az >= 0 && detail::equal_ignoring_case(l.names[std::size_t(l.az)], "az", 2) &&
      find_name(l.names, {"ax"}) >= 0 && find_name(l.names, {"ay"}) >= 0)
    l.az = -1;
  defaults(opt_.time, &l.t, kTimeNames, std::size(kTimeNames));
  if (l.x < 0 || l.y < 0) {
    reject(Status::parse_error, "neither numbers nor a header with x and y columns (a device banner?): '" +
                                    detail::excerpt_of_names(l.names) + "'; if it is the header, choose the columns by name");
    return false;
  }
  return true;
}

// Columns of a header-less line: 2 fields are x,y; 3 are azimuth,x,y;
// anything else must be chosen (a 4-column log may start with a sequence
// number and a time, neither of which is an azimuth).
bool StreamParser::Impl::resolve_positional(Layout& l) {
  for (const ColumnRef* r : {&opt_.x, &opt_.y, &opt_.azimuth, &opt_.time, &opt_.reference})
    if (!r->name.empty()) {
      reject_missing_column("column '" + r->name + "' chosen by name, but the input has no header line");
      return false;
    }
  l.x = opt_.x.index, l.y = opt_.y.index, l.az = opt_.azimuth.index, l.t = opt_.time.index;
  l.ref = opt_.reference.index;
  if (l.x < 0 && l.y < 0) {
    if (l.fields == 2 && l.az < 0) {
      l.x = 0, l.y = 1;
    } else if (l.fields == 3 && l.az < 0 && !opt_.azimuth.set()) {
      l.az = 0, l.x = 1, l.y = 2;
    } else if (l.az >= 0 && l.fields == 3) {
      const int rest[3][2] = {{1, 2}, {0, 2}, {0, 1}};
      if (l.az <= 2) l.x = rest[l.az][0], l.y = rest[l.az][1];
    }
  }
  if (l.x < 0 || l.y < 0) {
    const std::string what = std::to_string(l.fields) + (l.fields == 1 ? " column" : " columns") +
                             " and no header: cannot tell which hold x and y";
    reject(Status::parse_error, what);
    // Every line would be rejected alike: with two or more numbers a line is
    // data whose columns were not chosen, an error of the options, raised once.
    if (l.fields >= 2)
      column_error_ = {Status::invalid_argument,
                       "line " + std::to_string(counts_.lines) + ": " + what +
                           (l.fields > 3 ? " (or an azimuth)" : "") + "; choose them by 0-based index, 0 to " +
                           std::to_string(l.fields - 1)};
    return false;
  }
  return true;
}

// A column chosen by index must exist in the line that fixes the layout
// ("the header has 3 columns", "the line has 9 fields").
bool StreamParser::Impl::columns_fit(const Layout& l, const Line& ln, const char* line_is, const char* unit) {
  for (int c : {l.x, l.y, l.az, l.t, l.ref})
    if (c >= 0 && static_cast<std::size_t>(c) >= l.fields) {
      reject_missing_column("column index " + std::to_string(c) + " chosen, but " + line_is + " has " +
                            std::to_string(l.fields) + " " + unit + ": '" + detail::excerpt(ln.s, ln.n) + "'");
      return false;
    }
  return true;
}

}  // namespace magcal
