#include "cli/analyze_command.h"

#include <filesystem>
#include <ostream>

#include "analysis/database.h"
#include "analysis/report.h"
#include "cli/study_command.h"
#include "cli/study_simulate_command.h"
#include "study/simulate.h"

namespace gesturelab::cli {

CLI::App* AnalyzeCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "recognition tables, confusion matrix and ranking statistics of a study database, with a "
      "Markdown, HTML and CSV report");
  cmd->add_option("--db", db, "the study database (SQLite, opened read-only)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--out", out, "the report directory (created, or its files replaced)")
      ->required()
      ->type_name("DIR");
  cmd->add_flag("--include-incomplete", include_incomplete,
                "keep participants who did not complete the study");
  cmd->add_option("--max-failed-checks", max_failed_checks,
                  "leave out participants who failed more attention checks than this")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bootstrap", bootstrap, "participant bootstrap resamples (0 = off)")
      ->capture_default_str();
  cmd->add_option("--seed", seed, "seed of the bootstrap's resampling")->capture_default_str();
  return cmd;
}

int AnalyzeCommand::run(std::ostream& os) const {
  const analysis::StudyData data = analysis::readStudy(db);
  analysis::AnalysisOptions options;
  options.include_incomplete = include_incomplete;
  options.max_failed_checks = max_failed_checks;
  options.bootstrap_resamples = bootstrap;
  options.seed = seed;
  const analysis::Analysis a = analysis::analyze(data, options);
  const std::vector<analysis::ReportFile> files = analysis::renderReport(data, a);
  analysis::writeReport(out, files);
  os << analysis::recognitionTable(data, a) << "\nreport: " << out << "/report.html (" << out
     << "/report.md and " << files.size() - 2 << " CSV files)\n";
  return 0;
}

void demoStudy(const std::string& out_dir, const synth::DataDir& data, std::ostream& os) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string db = (fs::path(out_dir) / "study.sqlite").string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);  // the demo's own
  ApiSimulationRun run;
  run.stimuli_dir = (fs::path(out_dir) / "stimuli").string();
  run.db = db;
  run.participants = kDemoParticipants;
  run.seed = kDemoSeed;
  run.concurrency = kDemoParticipants;  // all at once: one commit serves many answers
  os << "\nSimulated study: " << run.participants
     << " participants through the study server, the camera observer\n";
  simulateWithCamera(run, data, os);
  AnalyzeCommand ac;
  ac.db = db;
  ac.out = (fs::path(out_dir) / "report").string();
  os << "\n";
  ac.run(os);
  os << "stimulus preview: " << (fs::path(run.stimuli_dir) / "preview.html").string() << "\n";
  const std::string people = (fs::path(out_dir) / "people.sqlite").string();
  os << "\nTo serve this study to people (participants at http://127.0.0.1:8080/; the admin page's "
        "URL with its token is printed when it starts):\n  gesturelab study serve --stimuli "
     << run.stimuli_dir << " --db " << people << "\n";
}

}  // namespace gesturelab::cli
