// `gesturelab study serve [--study FILE] [--stimuli DIR] --db FILE [--host 127.0.0.1]
// [--port 8080] [--admin-token T] [--lists N] [--rate-limit R] [--completion-code C]
// [--redirect URL] [--web DIR] [--quiet]`: serves a study definition, or the default study of a
// built stimulus set, to participants (study/server.h) until SIGINT or SIGTERM. With --study,
// --lists, --completion-code and --redirect are refused (the definition sets them).
#pragma once

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "study/server.h"

namespace gesturelab::cli {

struct StudyServeCommand {
  study::ServerOptions options;
  bool quiet = false;  // no request log

  // Adds `serve` under the `study` subcommand.
  CLI::App* add(CLI::App& study);
  bool selected() const { return serve_ != nullptr && serve_->parsed(); }
  // Prints the URLs (participant page, admin page with its token), then serves until a signal.
  // Throws study::StudyError (a malformed set, a database of another set, an address in use).
  int run(std::ostream& out) const;

 private:
  CLI::App* serve_ = nullptr;
};

// The participant pages next to the executable: EXE_DIR/../share/gesturelab/web (an install) or
// EXE_DIR/share/gesturelab/web (the build tree); empty when neither exists.
std::string defaultWebDir();

}  // namespace gesturelab::cli
