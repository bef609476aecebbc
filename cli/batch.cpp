// magcal batch: many captures, one unit each, calibrated on a bounded pool
// of threads; each unit's calibration document goes to DIR/<unit>.json, its
// row to the summaries, the database and the resume record, in the run's
// unit order whatever finished first. One unit at a time is held per
// thread (and a few finished ones waiting for their turn to be written):
// read, calibrate, write, drop.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <new>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <sys/stat.h>

#include "args.hpp"
#include "batch_manifest.hpp"
#include "batch_progress.hpp"
#include "batch_record_sqlite.hpp"
#include "batch_state.hpp"
#include "batch_summary.hpp"
#include "calibrate_file.hpp"
#include "commands.hpp"
#include "errors.hpp"
#include "heap_reuse.hpp"
#include "magcal.h"
#include "magcal/threads.hpp"
#include "sha256.hpp"

namespace {

// The same place on disk: the same existing file, or the same path once
// made absolute and normal (an output that does not exist yet).
bool same_place(const std::string& a, const std::string& b) {
  if (cli::same_file(a, b)) return true;
  std::error_code ea, eb;
  const auto pa = std::filesystem::weakly_canonical(a, ea), pb = std::filesystem::weakly_canonical(b, eb);
  return !ea && !eb && pa == pb;
}

constexpr char kBatchCmd[] = "batch";  // the command, in its messages
// The wasm CLI (Node) has no threads: its units run one at a time, and
// --jobs above 1 is refused rather than quietly ignored.
#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
constexpr long long kMaxJobs = 1;
constexpr char kJobsWhy[] = " (the Node CLI runs one unit at a time: --jobs 1; the native magcal runs units in parallel)";
#else
constexpr long long kMaxJobs = 1024;
constexpr char kJobsWhy[] = "";
#endif
// Exit status when the run completed but a unit failed or graded low.
constexpr int kUnitsFailed = 3;

// The calibrate options a unit may carry: those of `magcal calibrate`
// except its outputs (--out, --json) and --errors.
std::vector<cli::OptionDef> unit_option_spec() {
  std::vector<cli::OptionDef> spec;
  for (const cli::OptionDef& o : cli::find_command("calibrate")->options)
    if (o.name != "out" && o.name != "json" && o.name != "errors") spec.push_back(o);
  return spec;
}

// The unit's options in the definition's order, each once: the same options
// given in another order or repeated give the same string (and so match a
// previous run's record).
std::vector<std::string> canonical_words(const cli::Args& a, const std::vector<cli::OptionDef>& spec) {
  std::vector<std::string> words;
  for (const cli::OptionDef& o : spec) {
    if (o.takes_value) {
      if (const std::string* v = a.value(o.name)) words.insert(words.end(), {"--" + o.name, *v});
    } else if (a.has(o.name)) {
      words.push_back("--" + o.name);
    }
  }
  return words;
}

struct Plan {
  cli::BatchUnit unit;
  cli::CalibrateSettings settings;
  std::string options;  // canonical, as recorded
};

bool plan_unit(const cli::BatchUnit& u, const std::vector<std::string>& common, const std::vector<cli::OptionDef>& spec,
               Plan* p, std::string* err) {
  if (u.file == "-") return *err = u.origin + ": unit " + u.unit + ": a batch cannot read a capture from stdin", false;
  std::vector<std::string> words = common;
  words.insert(words.end(), u.options.begin(), u.options.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  cli::Args a;
  std::string why;
  if (!cli::parse_args(static_cast<int>(argv.size()), argv.data(), 0, spec, &a, &why) ||
      (a.help && (why = "--help is not a calibrate option", true)) ||
      (!a.positional.empty() && (why = "'" + a.positional[0] + "' is not an option", true)) ||
      !cli::calibrate_settings_from(a, &p->settings, &why))
    return *err = u.origin + ": unit " + u.unit + ": options: " + why, false;
  p->unit = u;
  p->options = cli::join_words(canonical_words(a, spec));
  return true;
}

struct Context {
  std::string out_dir;  // empty: no files per unit
  const cli::BatchState* state = nullptr;
  bool force = false;
  char min_grade = 'F';
  std::string version;
  std::optional<std::time_t> fixed_time;
};

struct UnitResult {
  cli::UnitRecord record;
  std::string calibration_json;    // the document, for the database; empty when the unit failed
  std::string calibration_sha256;  // of that document
  bool fresh = false;              // calibrated in this run: goes to the resume record
};

std::string now_utc(const Context& c) { return cli::iso_utc(c.fixed_time ? *c.fixed_time : std::time(nullptr)); }

bool write_atomically(const std::string& path, const std::string& text, std::string* err) {
  // A run killed mid-write leaves the old document or the new one, never half.
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) return *err = tmp + ": cannot write: " + std::strerror(errno), false;
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    *err = path + ": cannot write: " + std::strerror(errno ? errno : EIO);
    std::remove(tmp.c_str());
    return false;
  }
  return true;
}

bool read_small(const std::string& path, std::string* out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char buf[1 << 14];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) out->append(buf, n);
  const bool ok = !std::ferror(f);
  std::fclose(f);
  return ok;
}

void grade_against(const Context& c, cli::UnitRecord* r, const std::string& prefix) {
  if (r->calibrated && r->grade > c.min_grade) {
    r->status = "low_grade";
    r->message = prefix + "grade " + std::string(1, r->grade) + " is below --min-grade " + std::string(1, c.min_grade);
  }
}

void fail_unit(UnitResult* res, const std::string& message) {
  res->record.calibrated = false;
  res->record.status = "failed";
  res->record.message = message.substr(0, message.find('\n'));
}

// The previous run's calibration, when the input, the options and the
// library are the same and DIR/<unit>.json is still the document it wrote.
bool reuse_previous(const Plan& p, const Context& c, const std::string& json_path, UnitResult* res) {
  const cli::UnitState* prev = c.state ? c.state->find(p.unit.unit) : nullptr;
  if (c.force || !prev || prev->record.options != p.options || prev->record.library_version != c.version) return false;
  std::string hash, err, json;
  if (!cli::sha256_file(p.unit.file, &hash, &err) || hash != prev->record.input_sha256) return false;
  if (!read_small(json_path, &json) || cli::sha256_hex(json) != prev->calibration_sha256) return false;
  res->record = prev->record;
  res->record.file = p.unit.file;
  res->record.status = "skipped";
  res->record.message = "unchanged since " + prev->record.created_utc + " (same input, options and version)";
  res->calibration_json = std::move(json);
  res->calibration_sha256 = prev->calibration_sha256;
  grade_against(c, &res->record, res->record.message + "; ");
  return true;
}

// "; the previous calibration DIR/<unit>.json (of 2026-...) is kept", or
// nothing when there is none.
std::string kept_previous(const Plan& p, const Context& c, const std::string& json_path) {
  struct stat st;
  if (::stat(json_path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return std::string();
  // Its date, when it is still the document the resume record names.
  const cli::UnitState* prev = c.state ? c.state->find(p.unit.unit) : nullptr;
  std::string json;
  const bool dated = prev && read_small(json_path, &json) && cli::sha256_hex(json) == prev->calibration_sha256;
  return "; the previous calibration " + json_path + (dated ? " (of " + prev->record.created_utc + ")" : "") +
         " is kept";
}

void calibrate_unit(const Plan& p, const Context& c, UnitResult* res) {
  cli::UnitRecord& r = res->record;
  r.unit = p.unit.unit;
  r.file = p.unit.file;
  r.options = p.options;
  r.library_version = c.version;
  const std::string json_path = c.out_dir.empty() ? std::string() : c.out_dir + "/" + p.unit.unit + ".json";
  if (!json_path.empty() && cli::same_file(p.unit.file, json_path))
    return fail_unit(res, json_path + ": is the unit's input file; refusing to write the calibration over it");
  if (!json_path.empty() && reuse_previous(p, c, json_path, res)) return;

  cli::Sha256 hash;
  cli::ReadHooks hooks;
  hooks.on_bytes = [&hash](const char* data, std::size_t n) { hash.update(data, n); };
  cli::FileCalibration cal;
  std::string err;
  if (!cli::calibrate_file(p.unit.file, p.settings, hooks, &cal, &err)) {
    fail_unit(res, err);
    // The hash of what is there, when it can be read (a parse error stops the first read early).
    std::string whole, ignored;
    if (cli::sha256_file(p.unit.file, &whole, &ignored)) r.input_sha256 = whole;
    // The last good calibration stays in place (a new one replaces it only
    // by a rename once it is whole): a unit that fails on a rerun keeps
    // what the line can still use, and its row says so.
    if (!json_path.empty()) r.message += kept_previous(p, c, json_path);
    return;
  }
  r.input_sha256 = hash.hex();
  const magcal::CalibrationReport& rep = cal.report;
  r.calibrated = true;
  r.grade = rep.quality.grade;
  r.predicted_roll_rms_deg = rep.predicted_roll_rms_deg;
  r.K[0] = rep.K(0, 0), r.K[1] = rep.K(0, 1), r.K[2] = rep.K(1, 0), r.K[3] = rep.K(1, 1);
  r.b[0] = rep.b(0), r.b[1] = rep.b(1);
  r.samples_used = 0;
  r.samples_rejected = cal.stats.rejected;
  for (const magcal::AzimuthReport& az : rep.azimuths) {
    r.samples_used += az.used;
    r.samples_rejected += az.samples - az.used;
  }
  r.created_utc = now_utc(c);
  r.status = "ok";
  if (!json_path.empty() && !write_atomically(json_path, cal.json, &err)) return fail_unit(res, err);
  res->calibration_sha256 = cli::sha256_hex(cal.json);
  res->calibration_json = std::move(cal.json);
  res->fresh = !json_path.empty();
  grade_against(c, &r, "");
}

std::unique_ptr<UnitResult> process(const Plan& p, const Context& c) {
  auto res = std::make_unique<UnitResult>();
  try {
    calibrate_unit(p, c, res.get());
  } catch (const std::bad_alloc&) {
    fail_unit(res.get(), p.unit.file + ": out of memory (OUT_OF_MEMORY)");
  } catch (const std::exception& e) {
    fail_unit(res.get(), p.unit.file + ": internal error: " + e.what() + " (INTERNAL)");
  }
  if (res->record.created_utc.empty()) res->record.created_utc = now_utc(c);
  res->record.unit = p.unit.unit;
  res->record.file = p.unit.file;
  res->record.options = p.options;
  if (res->record.library_version.empty()) res->record.library_version = c.version;
  return res;
}

bool make_dirs(const std::string& dir, std::string* err) {
  std::string path;
  std::size_t start = 0;
  while (start <= dir.size()) {
    std::size_t slash = dir.find('/', start);
    if (slash == std::string::npos) slash = dir.size();
    path = dir.substr(0, slash);
    start = slash + 1;
    if (path.empty()) continue;
    if (::mkdir(path.c_str(), 0777) != 0 && errno != EEXIST)
      return *err = path + ": cannot create the folder: " + std::strerror(errno), false;
  }
  struct stat st;
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) return *err = dir + ": not a folder", false;
  return true;
}

// The time every unit is stamped with when the run must be reproducible.
bool fixed_time_from(const cli::Args& a, std::optional<std::time_t>* out, std::string* err) {
  if (const std::string* v = a.value("fixed-time")) {
    std::time_t t;
    if (!cli::parse_iso_utc(*v, &t))
      return *err = "option --fixed-time: '" + *v + "' is not YYYY-MM-DDTHH:MM:SSZ (a real UTC time)", false;
    *out = t;
  } else if (const char* e = std::getenv("SOURCE_DATE_EPOCH"); e && *e) {
    std::uint64_t s;
    if (!cli::to_u64("fixed-time", e, &s, err) || s > 253402300799ULL)
      return *err = std::string("SOURCE_DATE_EPOCH: '") + e + "' is not a count of seconds since 1970 (up to 9999)", false;
    *out = static_cast<std::time_t>(s);
  }
  return true;
}

std::string command_line(int argc, char** argv) {
  std::vector<std::string> words(argv, argv + argc);
  return cli::join_words(words);
}

}  // namespace

int run_batch(int argc, char** argv) {
  cli::Args a;
  if (const int rc = cli::begin_command(kBatchCmd, argc, argv, &a); rc >= 0) return rc;
  std::string err;

  unsigned jobs = static_cast<unsigned>(std::min<long long>(kMaxJobs, std::max(1u, std::thread::hardware_concurrency())));
  if (const std::string* v = a.value("jobs")) {
    long long n;
    if (!cli::to_int("jobs", *v, 1, kMaxJobs, &n, &err)) return cli::fail(kBatchCmd, err + kJobsWhy, 2);
    jobs = static_cast<unsigned>(n);
  }
  Context ctx;
  ctx.version = magcal_version();
  ctx.force = a.has("force");
  if (const std::string* v = a.value("min-grade")) {
    if (v->size() != 1 || (*v)[0] < 'A' || (*v)[0] > 'F')
      return cli::fail(kBatchCmd, "option --min-grade: '" + *v + "' is not a grade A (best) to F", 2);
    ctx.min_grade = (*v)[0];
  }
  cli::BatchProgress::Format progress_format = cli::BatchProgress::Format::none;
  if (const std::string* v = a.value("progress")) {
    if (*v == "text") progress_format = cli::BatchProgress::Format::text;
    else if (*v == "jsonl") progress_format = cli::BatchProgress::Format::jsonl;
    else return cli::fail(kBatchCmd, "option --progress: '" + *v + "' is not text or jsonl", 2);
  }
  if (!fixed_time_from(a, &ctx.fixed_time, &err)) return cli::fail(kBatchCmd, err, 2);
  if (ctx.force && !a.value("out-dir")) return cli::fail(kBatchCmd, "option --force needs --out-dir (it is what is reused)", 2);

  // The run's outputs: named, apart from each other and from the manifest
  // (a summary written over the manifest, or two outputs over each other,
  // would lose what was there without a word).
  const char* const kOutputs[] = {"summary", "summary-jsonl", "db"};
  for (std::size_t i = 0; i < std::size(kOutputs); ++i) {
    const std::string* path = a.value(kOutputs[i]);
    if (!path) continue;
    if (path->empty()) return cli::fail(kBatchCmd, std::string("option --") + kOutputs[i] + ": the path is empty", 2);
    if (const std::string* m = a.value("manifest"); m && same_place(*m, *path))
      return cli::fail(kBatchCmd, std::string("option --") + kOutputs[i] + ": " + *path + " is the --manifest file", 2);
    for (std::size_t j = 0; j < i; ++j)
      if (const std::string* other = a.value(kOutputs[j]); other && same_place(*other, *path))
        return cli::fail(kBatchCmd, std::string("option --") + kOutputs[i] + ": " + *path + " is also the --" + kOutputs[j] +
                                  " file",
                         2);
  }

  // The units, in the order of the manifest, then the operands. Every bad
  // row, duplicate and unit option is reported before the run stops: one
  // look at the manifest fixes them all.
  std::vector<cli::BatchUnit> units;
  std::vector<std::string> problems;
  if (const std::string* m = a.value("manifest"))
    if (!cli::units_from_manifest(*m, &units, &problems) && units.empty() && problems.size() == 1)
      return cli::fail(kBatchCmd, problems[0], 2);
  std::vector<cli::FolderNote> notes;
  if (!cli::units_from_operands(a.positional, &units, &notes, &err)) return cli::fail(kBatchCmd, err, 2);
  for (const cli::FolderNote& n : notes) cli::note(kBatchCmd, n.folder, n.text);
  // The run's own outputs are not captures: a folder's summary.csv from the
  // last run is passed over; one named as a unit is refused (it would be
  // overwritten while it is read).
  for (const char* output : {"summary", "summary-jsonl", "db"}) {
    const std::string* path = a.value(output);
    if (!path) continue;
    for (std::size_t i = 0; i < units.size(); ++i) {
      if (!cli::same_file(units[i].file, *path)) continue;
      if (!units[i].from_folder)
        return cli::fail(kBatchCmd, units[i].origin + ": unit " + units[i].unit + ": " + units[i].file + " is the --" + output +
                                  " file",
                         2);
      units.erase(units.begin() + static_cast<std::ptrdiff_t>(i--));
    }
  }
  if (units.empty() && problems.empty())
    return cli::fail(kBatchCmd, "no units: name capture files or folders, or give --manifest FILE.csv", 2);
  cli::check_unique_units(units, &problems);
  // Nor may an output be a unit's calibration document in --out-dir.
  if (const std::string* dir = a.value("out-dir"))
    for (const char* output : kOutputs)
      if (const std::string* path = a.value(output))
        for (const cli::BatchUnit& u : units)
          if (same_place(*dir + "/" + u.unit + ".json", *path))
            return cli::fail(kBatchCmd, std::string("option --") + output + ": " + *path + " is unit " + u.unit +
                                      "'s calibration in --out-dir",
                             2);

  // Every unit's options are read before any is calibrated: a mistyped
  // option in row 900 stops the run at the start, not after an hour.
  const std::vector<cli::OptionDef> spec = unit_option_spec();
  std::vector<std::string> common;
  for (const std::string& w : canonical_words(a, spec)) common.push_back(w);
  std::vector<Plan> plans(units.size());
  for (std::size_t i = 0; i < units.size(); ++i)
    if (!plan_unit(units[i], common, spec, &plans[i], &err)) problems.push_back(err);
  units.clear();
  if (!problems.empty()) {
    for (const std::string& p : problems) cli::fail(kBatchCmd, p, 2);
    return cli::fail(kBatchCmd, std::to_string(problems.size()) + (problems.size() == 1 ? " problem" : " problems") +
                              " in the units; nothing was calibrated", 2);
  }

  // The database first: one that cannot be opened (a newer schema; none in
  // the Node CLI) stops the run before a folder or a summary is written.
  std::unique_ptr<cli::CalibrationDb> db;
  if (const std::string* path = a.value("db"))
    if (!(db = cli::CalibrationDb::open_for_writing(*path, &err))) return cli::fail(kBatchCmd, err);
  cli::BatchState state;
  if (const std::string* dir = a.value("out-dir")) {
    ctx.out_dir = *dir;
    while (ctx.out_dir.size() > 1 && ctx.out_dir.back() == '/') ctx.out_dir.pop_back();
    if (!make_dirs(ctx.out_dir, &err) || !state.open(ctx.out_dir, &err)) return cli::fail(kBatchCmd, err);
    ctx.state = &state;
  }
  cli::SummaryWriter summary;
  const std::string* csv = a.value("summary");
  const std::string* jsonl = a.value("summary-jsonl");
  if (!summary.open(csv ? *csv : "", jsonl ? *jsonl : "", &err)) return cli::fail(kBatchCmd, err);
  std::int64_t run_id = 0;
  if (db) {
    cli::RunInfo info;
    info.started_utc = now_utc(ctx);
    info.library_version = ctx.version;
    info.command_line = command_line(argc, argv);
    info.jobs = static_cast<int>(jobs);
    info.units = plans.size();
    if (!db->begin_run(info, &run_id, &err)) return cli::fail(kBatchCmd, err);
  }

  // The pool's threads are the batch's parallelism; each calibration runs on
  // the thread that took it (the same report on any thread count).
  magcal::set_worker_threads(1);
  cli::keep_freed_heap_for_reuse();
  const std::size_t n = plans.size();
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, n));
  // Finished units wait in order to be written; a unit is started only
  // within this many of the next one to write, which bounds what waits (a
  // finished unit holds its document, a few kB). A short window stalls the
  // workers whenever the writer thread waits for a core: on two cores, 4 *
  // jobs + 4 left the second job at 1.78x the first on small units, 64 *
  // jobs gives 1.81x (docs/performance.md, "Batch").
  const std::size_t window = 64 * static_cast<std::size_t>(jobs);
  std::mutex mu;
  std::condition_variable ready, room;
  std::vector<std::unique_ptr<UnitResult>> slots(n);
  std::size_t next = 0, written = 0;
  bool stop = false, lost_unit = false;
  auto worker = [&] {
    while (true) {
      std::size_t i;
      {
        std::unique_lock<std::mutex> lk(mu);
        room.wait(lk, [&] { return stop || next >= n || next < written + window; });
        if (stop || next >= n) return;
        i = next++;
      }
      std::unique_ptr<UnitResult> res;
      try {
        res = process(plans[i], ctx);  // a unit's own failures are in its record
      } catch (...) {
        // Not even a record could be made (out of memory): the run stops.
        {
          std::lock_guard<std::mutex> lk(mu);
          lost_unit = true;
          stop = true;
        }
        ready.notify_all();
        room.notify_all();
        return;
      }
      {
        std::lock_guard<std::mutex> lk(mu);
        slots[i] = std::move(res);
      }
      ready.notify_one();
    }
  };
  // Stops and joins the workers on every way out of this function (an
  // exception from the writer included: a joinable thread must not be destroyed).
  std::vector<std::thread> pool;
  auto stop_pool = [&] {
    {
      std::lock_guard<std::mutex> lk(mu);
      stop = true;
    }
    room.notify_all();
    for (std::thread& t : pool)
      if (t.joinable()) t.join();
  };
  struct Joiner {
    const decltype(stop_pool)& f;
    ~Joiner() { f(); }
  } joiner{stop_pool};
  // One job runs on this thread, unit by unit, as the writer reaches it
  // (the same order, the same rows): no thread is started.
  if (jobs > 1)
    for (unsigned t = 0; t < jobs; ++t) pool.emplace_back(worker);

  cli::BatchProgress progress(progress_format, n);
  cli::RunTotals totals;
  bool run_failed = false;
  for (std::size_t w = 0; w < n && !run_failed; ++w) {
    std::unique_ptr<UnitResult> res;
    if (pool.empty()) {
      try {
        res = process(plans[w], ctx);  // one job: this thread calibrates the unit
      } catch (...) {
        err = "out of memory: a unit could not be recorded; the run stops (OUT_OF_MEMORY)";
        run_failed = true;
        break;
      }
    } else {
      std::unique_lock<std::mutex> lk(mu);
      ready.wait(lk, [&] { return slots[w] != nullptr || lost_unit; });
      if (!slots[w]) {
        err = "out of memory: a unit could not be recorded; the run stops (OUT_OF_MEMORY)";
        run_failed = true;
        break;
      }
      res = std::move(slots[w]);
      written = w + 1;
    }
    room.notify_all();
    const cli::UnitRecord& r = res->record;
    if (r.status == "ok") ++totals.ok;
    else if (r.status == "skipped") ++totals.skipped;
    else if (r.status == "low_grade") ++totals.low_grade;
    else ++totals.failed;
    if (r.status == "failed" || r.status == "low_grade") cli::fail(kBatchCmd, "unit " + r.unit + ": " + r.message);
    if (!summary.write(r, &err) || (db && !db->add(run_id, r, res->calibration_json, &err))) {
      run_failed = true;
      break;
    }
    if (res->fresh) {
      cli::UnitState s;
      s.record = r;
      s.calibration_sha256 = res->calibration_sha256;
      if (!state.put(s, &err)) {
        run_failed = true;
        break;
      }
    }
    progress.unit_done(r.unit, r.status);
  }
  stop_pool();
  if (run_failed) return cli::fail(kBatchCmd, err);

  totals.finished_utc = now_utc(ctx);
  if (!summary.close(&err)) return cli::fail(kBatchCmd, err);
  if (!ctx.out_dir.empty() && !state.compact(&err)) return cli::fail(kBatchCmd, err);
  if (db && !db->finish_run(run_id, totals, &err)) return cli::fail(kBatchCmd, err);
  progress.finish();
  std::printf("magcal batch: %zu units: %llu ok, %llu skipped, %llu low grade, %llu failed\n", n,
              static_cast<unsigned long long>(totals.ok), static_cast<unsigned long long>(totals.skipped),
              static_cast<unsigned long long>(totals.low_grade), static_cast<unsigned long long>(totals.failed));
  return totals.failed + totals.low_grade > 0 ? kUnitsFailed : 0;
}
