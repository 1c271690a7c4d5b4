#include "cli/study_serve_command.h"

#include <filesystem>
#include <iostream>
#include <ostream>

#include "cli/data_lookup.h"
#include "study/error.h"
#include "study/randomise.h"

namespace gesturelab::cli {

namespace fs = std::filesystem;

std::string defaultWebDir() {
  const std::string exe = currentExecutable();
  if (exe.empty()) return "";
  const fs::path dir = fs::path(exe).parent_path();
  for (const fs::path& p :
       {dir / ".." / "share" / "gesturelab" / "web", dir / "share" / "gesturelab" / "web"}) {
    std::error_code ec;
    if (fs::is_regular_file(p / "index.html", ec)) return fs::weakly_canonical(p).string();
  }
  return "";
}

CLI::App* StudyServeCommand::add(CLI::App& study) {
  serve_ = study.add_subcommand(
      "serve",
      "serve a study (a definition, or the default study of a built stimulus set) to participants "
      "(until Ctrl-C)");
  serve_
      ->add_option("--study", options.study_file,
                   "the study definition (XML; docs/formats.md section 17); default: the "
                   "default study of --stimuli")
      ->type_name("FILE");
  serve_
      ->add_option("--stimuli", options.stimuli_dir,
                   "the built stimulus set (its manifest.json); required unless the definition "
                   "names it")
      ->type_name("DIR");
  serve_
      ->add_option("--db", options.db_path,
                   "the study database (created when absent, else resumed)")
      ->required()
      ->type_name("FILE");
  serve_->add_option("--host", options.host, "address to bind")->capture_default_str();
  serve_->add_option("--port", options.port, "port to bind (0: any free port, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  serve_->add_option("--admin-token", options.admin_token,
                     "token of the admin pages (default: a random one, printed)");
  serve_->add_option("--lists", options.lists, "balanced lists the pairs are dealt into")
      ->capture_default_str()
      ->check(CLI::Range(1, study::kMaxLists));
  serve_
      ->add_option("--rate-limit", options.rate_limit,
                   "requests per second per client address (0: no limit)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  serve_->add_option("--completion-code", options.completion_code,
                     "the code shown (and redirected with) at the end");
  serve_
      ->add_option("--redirect", options.redirect,
                   "the redirect after the last answer; CODE is the completion code")
      ->capture_default_str();
  serve_
      ->add_option("--web", options.web_dir,
                   "the participant pages (default: the installed study/web)")
      ->type_name("DIR");
  serve_->add_flag("--quiet", quiet, "no request log on stderr");
  return serve_;
}

int StudyServeCommand::run(std::ostream& out) const {
  // A definition sets these itself: giving them too is refused, never silently overridden.
  if (!options.study_file.empty())
    for (const char* name : {"--lists", "--completion-code", "--redirect"})
      if (serve_->count(name) > 0)
        throw study::StudyError(name, std::string("the study definition ") + options.study_file +
                                          " sets this; change it there (docs/formats.md "
                                          "section 17)");
  study::ServerOptions o = options;
  if (o.web_dir.empty()) o.web_dir = defaultWebDir();
  if (!quiet) o.log = &std::cerr;
  study::StudyServer server(o);
  const std::string base = "http://" + o.host + ":" + std::to_string(server.port());
  out << "listening on " << base << "/\n"
      << "participants: " << base << "/?PROLIFIC_PID=ID&STUDY_ID=STUDY&SESSION_ID=SESSION\n"
      << "admin: " << base << "/admin?token=" << server.adminToken() << "\n"
      << "database: " << o.db_path << " (" << server.participantCount() << " participants)\n"
      << std::flush;
  const bool ok = study::runUntilSignal(server);
  out << (ok ? "stopped\n" : "the server stopped with an error\n") << std::flush;
  return ok ? 0 : 1;
}

}  // namespace gesturelab::cli
