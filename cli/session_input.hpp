// A capture session as calibrate input: the "magcal.session" document that
// magcal capture (Node) writes and the page exports, read and checked here
// for both CLIs, and the samples each of its azimuths contributes by the
// core's turn selection (magcal/turn_selection.hpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace cli {

// True when `path` names a file whose text (after a UTF-8 byte order mark
// and white space, within its first 256 bytes) starts with '{': a session,
// since no capture text is a JSON object. False for "-" and for a file that
// cannot be read (the text reader then says why).
bool looks_like_session(const std::string& path);

// The selected samples of every azimuth, in the document's order.
struct SessionSets {
  std::vector<double> azimuth_deg;
  std::vector<std::vector<double>> xy;  // interleaved x,y per azimuth
  std::size_t total_samples = 0;        // every sample of the session, selected or not
};

// Reads the session at `path` (untrusted: every field is checked, the text
// is capped at magcal::limits::session_max_text_bytes and the samples at the
// document's caps). False with *err "MESSAGE (STATUS)", the message naming
// the field and, for a sample, its index: "not a magcal.session document:
// field \"azimuths[2].x\" holds 10 base64 characters, expected 16 for 1
// samples (SCHEMA_ERROR)", or the azimuths without their selected turn
// (INSUFFICIENT_COVERAGE). Thread safe.
bool read_session(const std::string& path, SessionSets* out, std::string* err);

}  // namespace cli
