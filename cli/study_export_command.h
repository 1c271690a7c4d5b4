// `gesturelab study export --db FILE [--out FILE.csv]`: the study database's long-format CSV
// (one row per response, study/export.h), the same bytes as the running server's
// /admin/export.csv. Reads the database read-only; writes the CSV atomically (base/file_io.h),
// or to standard output without --out.
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

namespace gesturelab::cli {

struct StudyExportCommand {
  std::string db;
  std::string out;  // empty: standard output

  // Adds `export` under the `study` subcommand.
  CLI::App* add(CLI::App& study);
  bool selected() const { return export_ != nullptr && export_->parsed(); }
  // Throws study::StudyError (a missing file, not a study database) or base::FileError (the
  // output cannot be written); nothing is written then.
  int run(std::ostream& out) const;

 private:
  CLI::App* export_ = nullptr;
};

}  // namespace gesturelab::cli
