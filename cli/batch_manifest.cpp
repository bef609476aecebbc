#include "batch_manifest.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>

#include <dirent.h>
#include <sys/stat.h>

namespace cli {
namespace {

constexpr std::size_t kMaxManifestBytes = std::size_t(64) << 20;
constexpr std::size_t kMaxUnitId = 128;

bool bad(std::string* err, std::string message) {
  *err = std::move(message);
  return false;
}

std::string stem_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::size_t dot = name.find_last_of('.');
  if (dot != std::string::npos && dot > 0) name.resize(dot);
  return name;
}

bool has_capture_extension(const std::string& name) {
  auto ends = [&](const char* ext) {
    const std::size_t n = std::strlen(ext);
    return name.size() > n && name.compare(name.size() - n, n, ext) == 0;
  };
  return ends(".csv") || ends(".txt");
}

std::string folder_of(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// One CSV record of a line (no embedded newlines): fields, quotes removed.
bool split_csv_line(const std::string& line, std::vector<std::string>* fields, std::string* why) {
  fields->clear();
  std::string field;
  std::size_t i = 0;
  while (true) {
    field.clear();
    if (i < line.size() && line[i] == '"') {
      ++i;
      while (true) {
        if (i >= line.size()) return bad(why, "unterminated quoted field");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        field += line[i++];
      }
      if (i < line.size() && line[i] != ',') return bad(why, "text after a closing quote");
    } else {
      while (i < line.size() && line[i] != ',') {
        if (line[i] == '"') return bad(why, "a quote inside an unquoted field");
        field += line[i++];
      }
    }
    fields->push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return true;
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t')) --b;
  return s.substr(a, b - a);
}

bool read_whole(const std::string& path, std::string* out, std::string* err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return bad(err, path + ": cannot open: " + std::strerror(errno));
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, std::fclose);
  char buf[1 << 14];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (out->size() + n > kMaxManifestBytes)
      return bad(err, path + ": larger than " + std::to_string(kMaxManifestBytes) + " bytes");
    out->append(buf, n);
  }
  if (std::ferror(f)) return bad(err, path + ": cannot read: " + std::strerror(errno ? errno : EIO));
  return true;
}

}  // namespace

bool valid_unit_id(const std::string& id, std::string* why) {
  if (id.empty()) return bad(why, "the unit id is empty");
  if (id.size() > kMaxUnitId) return bad(why, "the unit id is longer than " + std::to_string(kMaxUnitId) + " bytes");
  if (id[0] == '.') return bad(why, "the unit id '" + id + "' starts with '.'");
  for (char c : id) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '.' ||
                    c == '_' || c == '-';
    if (!ok) return bad(why, "the unit id '" + id + "' holds a character other than A-Z a-z 0-9 . _ -");
  }
  return true;
}

bool units_from_operands(const std::vector<std::string>& operands, std::vector<BatchUnit>* out, std::string* err) {
  for (const std::string& op : operands) {
    struct stat st;
    std::vector<std::string> files;
    const bool folder = ::stat(op.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    if (folder) {
      DIR* d = ::opendir(op.c_str());
      if (!d) return bad(err, op + ": cannot read the folder: " + std::strerror(errno));
      while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name.empty() || name[0] == '.' || !has_capture_extension(name)) continue;
        const std::string path = (op.back() == '/' ? op : op + "/") + name;
        struct stat entry;
        if (::stat(path.c_str(), &entry) == 0 && S_ISDIR(entry.st_mode)) continue;  // a folder named x.csv
        files.push_back(path);
      }
      ::closedir(d);
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(op);
    }
    for (const std::string& f : files) {
      BatchUnit u;
      u.unit = stem_of(f);
      u.file = f;
      u.origin = f;
      u.from_folder = folder;
      std::string why;
      if (!valid_unit_id(u.unit, &why)) return bad(err, f + ": " + why + "; name the unit in a --manifest");
      out->push_back(std::move(u));
    }
  }
  return true;
}

bool units_from_manifest(const std::string& path, std::vector<BatchUnit>* out, std::string* err) {
  std::string text;
  if (!read_whole(path, &text, err)) return false;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  const std::string base = folder_of(path);
  int col_unit = -1, col_file = -1, col_options = -1;
  std::size_t columns = 0;
  bool header = false;
  std::size_t line_no = 0, start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    std::vector<std::string> fields;
    std::string why;
    if (!split_csv_line(line, &fields, &why)) return bad(err, where + why);
    if (!header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name = trim(fields[i]);
        int* slot = name == "unit" ? &col_unit : name == "file" ? &col_file : name == "options" ? &col_options : nullptr;
        if (!slot)
          return bad(err, where + "unknown column '" + name +
                              "' (the first line is the header: unit,file and optionally options)");
        if (*slot >= 0) return bad(err, where + "column '" + name + "' appears twice");
        *slot = static_cast<int>(i);
      }
      if (col_unit < 0 || col_file < 0)
        return bad(err, where + "the header must name the columns unit and file (options is optional)");
      columns = fields.size();
      header = true;
      continue;
    }
    if (fields.size() != columns)
      return bad(err, where + std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
    BatchUnit u;
    u.unit = trim(fields[col_unit]);
    u.file = trim(fields[col_file]);
    u.origin = path + ":" + std::to_string(line_no);
    if (!valid_unit_id(u.unit, &why)) return bad(err, where + why);
    if (u.file.empty()) return bad(err, where + "unit " + u.unit + ": the file is empty");
    if (u.file[0] != '/' && !base.empty()) u.file = base + u.file;
    if (col_options >= 0 && !split_words(fields[col_options], &u.options, &why))
      return bad(err, where + "options: " + why);
    out->push_back(std::move(u));
  }
  if (!header) return bad(err, path + ": no header line (unit,file[,options])");
  return true;
}

bool split_words(const std::string& text, std::vector<std::string>* words, std::string* err) {
  words->clear();
  std::size_t i = 0;
  while (true) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    if (i >= text.size()) break;
    std::string w;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') {
      if (text[i] == '\'' || text[i] == '"') {
        const char q = text[i++];
        const std::size_t close = text.find(q, i);
        if (close == std::string::npos) return bad(err, std::string("unterminated ") + q + " quote");
        w += text.substr(i, close - i);
        i = close + 1;
      } else {
        w += text[i++];
      }
    }
    words->push_back(w);
  }
  return true;
}

std::string join_words(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    const bool plain = !w.empty() && w.find_first_of(" \t'\"") == std::string::npos;
    if (plain) out += w;
    else if (w.find('\'') == std::string::npos) out += "'" + w + "'";
    else out += "\"" + w + "\"";
  }
  return out;
}

bool check_unique_units(const std::vector<BatchUnit>& units, std::string* err) {
  std::map<std::string, const BatchUnit*> seen;
  for (const BatchUnit& u : units) {
    auto [it, fresh] = seen.emplace(u.unit, &u);
    if (!fresh)
      return bad(err, u.origin + ": unit " + u.unit + " is also named by " + it->second->origin +
                          " (each unit writes its own <unit>.json)");
  }
  return true;
}

}  // namespace cli
