// Which units a `magcal batch` run calibrates, in order: from operands (files,
// and the *.csv / *.txt files of directories) or from a manifest CSV with
// the columns unit,file[,options].
#pragma once

#include <string>
#include <vector>

namespace cli {

struct BatchUnit {
  std::string unit;                  // the unit's id (its serial number): also DIR/<unit>.json
  std::string file;                  // the capture, as it is opened
  std::vector<std::string> options;  // this unit's extra calibrate flags, as words ("--x", "mag_x")
  std::string origin;                // where it was named: "MANIFEST:LINE" or the operand
  bool from_folder = false;          // found in a folder operand (not named by the user)
};

// A unit id names a file in the output folder: 1 to 128 of A-Z a-z 0-9 . _ -,
// not starting with '.' ("4711", "SN-0042_b"). False with *why.
bool valid_unit_id(const std::string& id, std::string* why);

// Operands in order: a directory gives its *.csv and *.txt files (not
// hidden ones, not folders, not recursing) in byte order of their names, anything else is
// one file (one that cannot be opened fails as its unit, not here). The
// unit id is the file name without its last extension. False with *err on
// an unreadable directory or a name that is not a valid unit id.
bool units_from_operands(const std::vector<std::string>& operands, std::vector<BatchUnit>* out, std::string* err);

// A manifest: a header naming the columns unit and file, optionally options
// (any order), then one unit per line; fields may be quoted as in RFC 4180
// ("a ""b"""); blank lines and lines starting with '#' are skipped. A
// relative file is taken from the manifest's folder. False with *err as
// "MANIFEST:LINE: what".
bool units_from_manifest(const std::string& path, std::vector<BatchUnit>* out, std::string* err);

// Words of an options field: separated by blanks, with '...' or "..." for a
// word holding blanks. False with *err on an unterminated quote.
bool split_words(const std::string& text, std::vector<std::string>* words, std::string* err);

// The words joined back, quoted where split_words needs it.
std::string join_words(const std::vector<std::string>& words);

// False with *err naming both places when two units share an id (they would
// write the same DIR/<unit>.json).
bool check_unique_units(const std::vector<BatchUnit>& units, std::string* err);

}  // namespace cli
