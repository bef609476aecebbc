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

// What a folder operand passed over: the folder and the note ("passed over ...").
struct FolderNote {
  std::string folder, text;
};

// Operands in order: a directory gives its *.csv and *.txt files (not
// hidden ones, not folders, not recursing) in byte order of their names, anything else is
// one file (one that cannot be opened fails as its unit, not here). The
// unit id is the file name without its last extension. What a folder
// passed over is appended to *notes, counted by kind with the first names
// ("passed over 1 file not named *.csv or *.txt (notes.md), 1 folder (old.csv)").
// False with *err on an unreadable directory, a directory that holds no
// capture, or a name that is not a valid unit id.
bool units_from_operands(const std::vector<std::string>& operands, std::vector<BatchUnit>* out,
                         std::vector<FolderNote>* notes, std::string* err);

// A manifest: a header naming the columns unit and file, optionally options
// (any order), then one unit per line; fields may be quoted as in RFC 4180
// ("a ""b"""); blank lines and lines starting with '#' are skipped. A
// relative file is taken from the manifest's folder. Every bad row is
// appended to *problems as "MANIFEST:LINE: what" and the rows after it are
// still read (a bad header, or an unreadable file, is one problem and ends
// the reading); false when there was any.
bool units_from_manifest(const std::string& path, std::vector<BatchUnit>* out, std::vector<std::string>* problems);

// Words of an options field: separated by blanks, with '...' or "..." for a
// word holding blanks. False with *err on an unterminated quote.
bool split_words(const std::string& text, std::vector<std::string>* words, std::string* err);

// The words joined back, quoted where split_words needs it.
std::string join_words(const std::vector<std::string>& words);

// Appends to *problems, naming both places, each unit whose id an earlier
// unit has (they would write the same DIR/<unit>.json); false when any.
bool check_unique_units(const std::vector<BatchUnit>& units, std::vector<std::string>* problems);

}  // namespace cli
