// The verification as JSON (verification_json in magcal/verify_fields.hpp),
// written from the field table in the layout of JavaScript's
// JSON.stringify(value, null, 2), so that the document is the same whichever
// layer writes it.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "magcal/verify_fields.hpp"

namespace magcal {
namespace {

// A double as JavaScript prints it: the shortest decimal that reads back
// as the same double, in plain notation from 1e-7 to 1e21, else d.ddde+-x.
std::string js_number(double x) {
  if (!std::isfinite(x)) return "null";
  if (x == 0) return "0";
  char b[40];
  int prec = 1;
  for (; prec < 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*e", prec - 1, x);
    if (std::strtod(b, nullptr) == x) break;
  }
  std::snprintf(b, sizeof b, "%.*e", prec - 1, x);
  // b: [-]d[.ddd]e[+-]xx
  std::string s(b), digits;
  const bool negative = s[0] == '-';
  const std::size_t epos = s.find('e');
  for (std::size_t i = negative ? 1 : 0; i < epos; ++i)
    if (s[i] != '.') digits += s[i];
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  const int k = static_cast<int>(digits.size());
  const int n = std::atoi(s.c_str() + epos + 1) + 1;  // x = 0.digits * 10^n
  std::string out = negative ? "-" : "";
  if (k <= n && n <= 21) {
    out += digits + std::string(static_cast<std::size_t>(n - k), '0');
  } else if (0 < n && n <= 21) {
    out += digits.substr(0, static_cast<std::size_t>(n)) + "." + digits.substr(static_cast<std::size_t>(n));
  } else if (-6 < n && n <= 0) {
    out += "0." + std::string(static_cast<std::size_t>(-n), '0') + digits;
  } else {
    out += digits.substr(0, 1);
    if (k > 1) out += "." + digits.substr(1);
    out += (n - 1 < 0 ? "e-" : "e+") + std::to_string(std::abs(n - 1));
  }
  return out;
}

std::string js_string(const char* s) {
  std::string out = "\"";
  for (const char* p = s; *p; ++p) {
    const unsigned char ch = static_cast<unsigned char>(*p);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += *p;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", ch);
      out += b;
    } else {
      out += *p;
    }
  }
  return out + "\"";
}

class Writer {
 public:
  Writer(const Verification& v, std::string& out) : v_(v), out_(out) { fields_ = verify_fields(&count_); }

  // The members of `parent` (the rows after index `first` whose names start
  // with prefix), for list entry `entry`; returns the index after them.
  std::size_t members(std::size_t first, const std::string& prefix, std::size_t entry, int depth, bool& any) {
    std::size_t j = first;
    while (j < count_ && std::strncmp(fields_[j].name, prefix.c_str(), prefix.size()) == 0) {
      const VerifyField& f = fields_[j];
      const std::string name = f.name;
      open_member(depth, verify_field_key(f.name), any);
      const VerifyValue val = f.get(v_, entry);
      const std::string child = name + ".";
      std::size_t next = j + 1;
      while (next < count_ && std::strncmp(fields_[next].name, child.c_str(), child.size()) == 0) ++next;
      if (f.kind == VerifyFieldKind::group) {
        if (val.is_null) {
          out_ += "null";
        } else {
          bool inner = false;
          out_ += "{";
          members(j + 1, child, entry, depth + 1, inner);
          close(depth, inner, '}');
        }
      } else if (f.kind == VerifyFieldKind::list) {
        const std::size_t n = static_cast<std::size_t>(val.number);
        out_ += "[";
        for (std::size_t e = 0; e < n; ++e) {
          out_ += e ? ",\n" : "\n";
          indent(depth + 1);
          bool inner = false;
          out_ += "{";
          members(j + 1, child, e, depth + 2, inner);
          close(depth + 1, inner, '}');
        }
        close(depth, n > 0, ']');
      } else if (val.is_null) {
        out_ += "null";
      } else if (f.kind == VerifyFieldKind::text) {
        out_ += js_string(val.text);
      } else if (f.kind == VerifyFieldKind::flag) {
        out_ += val.number != 0 ? "true" : "false";
      } else {
        out_ += js_number(val.number);
      }
      j = next;
    }
    return j;
  }

  void open_member(int depth, const std::string& key, bool& any) {
    out_ += any ? ",\n" : "\n";
    any = true;
    indent(depth);
    out_ += js_string(key.c_str()) + ": ";
  }
  void close(int depth, bool any, char c) {
    if (any) {
      out_ += "\n";
      indent(depth);
    }
    out_ += c;
  }
  void indent(int depth) { out_.append(static_cast<std::size_t>(2 * depth), ' '); }

 private:
  const Verification& v_;
  std::string& out_;
  const VerifyField* fields_;
  std::size_t count_ = 0;
};

}  // namespace

std::string verification_json(const Verification& v, const std::string& input, const std::string& reference) {
  std::string out = "{\n  \"schema\": \"magcal.verification\",\n  \"version\": 1,\n  \"input\": " +
                    js_string(input.c_str()) + ",\n  \"reference\": " + js_string(reference.c_str());
  bool any = true;
  Writer(v, out).members(0, "", 0, 1, any);
  out += "\n}\n";
  return out;
}

}  // namespace magcal
