#include "batch_manifest.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>

#include <dirent.h>
#include <sys/stat.h>

#include "errors.hpp"

namespace cli {
namespace {

constexpr std::size_t kMaxManifestBytes = std::size_t(64) << 20;
constexpr std::size_t kMaxUnitId = 128;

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

namespace {

// What a folder operand holds: its captures, and what it passed over.
struct FolderScan {
  std::vector<std::string> files;               // the captures, sorted
  std::vector<std::string> hidden, other, dirs;  // names passed over, by kind
};

bool scan_folder(const std::string& op, FolderScan* scan, std::string* err) {
  DIR* d = ::opendir(op.c_str());
  if (!d) return bad(err, op + ": cannot read the folder: " + std::strerror(errno));
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const std::string path = (op.back() == '/' ? op : op + "/") + name;
    struct stat entry;
    if (name[0] == '.') scan->hidden.push_back(name);
    else if (::stat(path.c_str(), &entry) == 0 && S_ISDIR(entry.st_mode)) scan->dirs.push_back(name);
    else if (!has_capture_extension(name)) scan->other.push_back(name);
    else scan->files.push_back(path);
  }
  ::closedir(d);
  for (auto* v : {&scan->files, &scan->hidden, &scan->other, &scan->dirs}) std::sort(v->begin(), v->end());
  return true;
}

// "2 files not named *.csv or *.txt (notes.md, a.json)": a kind, counted,
// with the first few names.
std::string passed_over(const std::vector<std::string>& names, const char* one, const char* many) {
  std::string text = std::to_string(names.size()) + " " + (names.size() == 1 ? one : many) + " (";
  for (std::size_t i = 0; i < names.size() && i < 3; ++i) text += (i ? ", " : "") + names[i];
  return text + (names.size() > 3 ? ", ...)" : ")");
}

std::string passed_over_text(const FolderScan& scan) {
  std::string text;
  auto add = [&](const std::vector<std::string>& names, const char* one, const char* many) {
    if (!names.empty()) text += (text.empty() ? "" : ", ") + passed_over(names, one, many);
  };
  add(scan.other, "file not named *.csv or *.txt", "files not named *.csv or *.txt");
  add(scan.dirs, "folder", "folders");
  add(scan.hidden, "hidden entry", "hidden entries");
  return text;
}

}  // namespace

bool units_from_operands(const std::vector<std::string>& operands, std::vector<BatchUnit>* out,
                         std::vector<FolderNote>* notes, std::string* err) {
  for (const std::string& op : operands) {
    struct stat st;
    FolderScan scan;
    const bool folder = ::stat(op.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    if (folder) {
      if (!scan_folder(op, &scan, err)) return false;
      const std::string over = passed_over_text(scan);
      // A folder that gives no unit is a wrong path or a wrong folder, not an empty part of the run.
      if (scan.files.empty())
        return bad(err, op + ": the folder holds no capture (*.csv, *.txt)" + (over.empty() ? "" : "; passed over " + over));
      if (!over.empty()) notes->push_back({op, "passed over " + over});
    } else {
      scan.files.push_back(op);
    }
    for (const std::string& f : scan.files) {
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

bool units_from_manifest(const std::string& path, std::vector<BatchUnit>* out, std::vector<std::string>* problems) {
  std::string text, err;
  if (!read_whole(path, &text, &err)) return problems->push_back(err), false;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
  const std::string base = folder_of(path);
  int col_unit = -1, col_file = -1, col_options = -1;
  std::size_t columns = 0;
  bool header = false;
  std::size_t line_no = 0, start = 0;
  // A bad row is reported and the next one read: every bad row in one run,
  // not one per attempt. A bad header stops the reading (no row can be read).
  auto row_problem = [&](const std::string& where, const std::string& what) { problems->push_back(where + what); };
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
    if (!split_csv_line(line, &fields, &why)) {
      if (!header) return problems->push_back(where + why), false;
      row_problem(where, why);
      continue;
    }
    if (!header) {
      for (std::size_t i = 0; i < fields.size(); ++i) {
        const std::string name = trim(fields[i]);
        int* slot = name == "unit" ? &col_unit : name == "file" ? &col_file : name == "options" ? &col_options : nullptr;
        if (!slot)
          return problems->push_back(where + "unknown column '" + name +
                                     "' (the first line is the header: unit,file and optionally options)"),
                 false;
        if (*slot >= 0) return problems->push_back(where + "column '" + name + "' appears twice"), false;
        *slot = static_cast<int>(i);
      }
      if (col_unit < 0 || col_file < 0)
        return problems->push_back(where + "the header must name the columns unit and file (options is optional)"),
               false;
      columns = fields.size();
      header = true;
      continue;
    }
    if (fields.size() != columns) {
      row_problem(where, std::to_string(fields.size()) + " fields, the header has " + std::to_string(columns));
      continue;
    }
    BatchUnit u;
    u.unit = trim(fields[col_unit]);
    u.file = trim(fields[col_file]);
    u.origin = path + ":" + std::to_string(line_no);
    if (!valid_unit_id(u.unit, &why)) {
      row_problem(where, why);
      continue;
    }
    if (u.file.empty()) {
      row_problem(where, "unit " + u.unit + ": the file is empty");
      continue;
    }
    if (u.file[0] != '/' && !base.empty()) u.file = base + u.file;
    if (col_options >= 0 && !split_words(fields[col_options], &u.options, &why)) {
      row_problem(where, "options: " + why);
      continue;
    }
    out->push_back(std::move(u));
  }
  if (!header) return problems->push_back(path + ": no header line (unit,file[,options])"), false;
  return problems->empty();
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

bool check_unique_units(const std::vector<BatchUnit>& units, std::vector<std::string>* problems) {
  std::map<std::string, const BatchUnit*> seen;
  const std::size_t before = problems->size();
  for (const BatchUnit& u : units) {
    auto [it, fresh] = seen.emplace(u.unit, &u);
    if (!fresh)
      problems->push_back(u.origin + ": unit " + u.unit + " is also named by " + it->second->origin +
                          " (each unit writes its own <unit>.json)");
  }
  return problems->size() == before;
}

}  // namespace cli
