#include "cli/study_export_command.h"

#include <ostream>

#include "base/file_io.h"
#include "study/export.h"

namespace gesturelab::cli {

CLI::App* StudyExportCommand::add(CLI::App& study) {
  export_ = study.add_subcommand(
      "export", "the study database's responses as one long-format CSV (one row per response)");
  export_->add_option("--db", db, "the study database (read only)")->required()->type_name("FILE");
  export_->add_option("--out", out, "the CSV to write (default: standard output)")
      ->type_name("FILE.csv");
  return export_;
}

int StudyExportCommand::run(std::ostream& os) const {
  // Everything is read before anything is written: a failure leaves no file.
  const std::string csv = study::exportResponsesCsvFile(db);
  if (out.empty()) {
    os << csv << std::flush;
  } else {
    base::writeFileAtomic(out, csv);
  }
  return 0;
}

}  // namespace gesturelab::cli
