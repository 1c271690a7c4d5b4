// runUntilSignal (study/server.h): SIGINT and SIGTERM write a byte to a pipe, the only thing
// a signal handler may safely do here; a watcher thread reads it and stops the server.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <thread>

#include "study/error.h"
#include "study/server.h"

namespace gesturelab::study {

namespace {
int g_signal_pipe = -1;
extern "C" void onSignal(int) {
  if (g_signal_pipe >= 0) {
    const char byte = 1;
    [[maybe_unused]] const ssize_t n = ::write(g_signal_pipe, &byte, 1);
  }
}
}  // namespace

bool runUntilSignal(StudyServer& server) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC | O_NONBLOCK) != 0) throw StudyError("pipe", std::strerror(errno));
  g_signal_pipe = fds[1];
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int);
  ::sigaction(SIGTERM, &sa, &old_term);
  std::thread watcher([&server, rd = fds[0]] {
    pollfd pfd{rd, POLLIN, 0};
    while (::poll(&pfd, 1, -1) < 0 && errno == EINTR) {
    }
    server.stop();
  });
  const bool ok = server.run();
  onSignal(0);  // wakes the watcher when run() ended for another reason
  watcher.join();
  ::sigaction(SIGINT, &old_int, nullptr);
  ::sigaction(SIGTERM, &old_term, nullptr);
  g_signal_pipe = -1;
  ::close(fds[0]);
  ::close(fds[1]);
  return ok;
}

}  // namespace gesturelab::study
