// StudyServer's start-up: an address that cannot be bound is a StudyError naming it (the server
// starts its committer thread only once it has bound and listens, so a failed start leaves no
// thread behind), and the database it opened stays usable; the listen queue holds a burst of
// simultaneous connections (kListenBacklog, not httplib's 5).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>
#include <vector>

#include "study/error.h"
#include "study/server.h"
#include "study/study_set.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

ServerOptions optionsIn(const testing::TempDir& dir) {
  testing::writeSet(dir.path() / "set");
  ServerOptions o;
  o.stimuli_dir = dir.file("set");
  o.db_path = dir.file("study.sqlite");
  o.port = 0;
  o.rate_limit = 0;
  return o;
}

TEST(StudyServerStart, AnAddressInUseIsAStudyErrorAndTheDatabaseStaysUsable) {
  testing::TempDir dir("gesturelab_study_start");
  // A port held by a plain listening socket (no SO_REUSEPORT, so nobody else can bind it).
  const int held = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(held, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  ASSERT_EQ(::listen(held, 1), 0);
  socklen_t len = sizeof a;
  ASSERT_EQ(::getsockname(held, reinterpret_cast<sockaddr*>(&a), &len), 0);
  const int port = ntohs(a.sin_port);

  ServerOptions o = optionsIn(dir);
  o.port = port;
  try {
    StudyServer server(o);
    FAIL() << "bound a port that is in use";
  } catch (const StudyError& e) {
    EXPECT_EQ(std::string(e.what()),
              "127.0.0.1:" + std::to_string(port) + ": cannot bind the address");
  }
  ::close(held);
  o.port = 0;
  StudyServer again(o);  // the same database, created by the failed start, opens
  EXPECT_EQ(again.participantCount(), 0u);
}

TEST(StudyServerStart, TheListenQueueHoldsABurstOfConnections) {
  testing::TempDir dir("gesturelab_study_burst");
  StudyServer server(optionsIn(dir));
  // Bound and listening, but not accepting yet (run() not called): the kernel completes the
  // handshake of as many connections as the listen backlog holds and drops the SYNs of the
  // rest (their clients would retry after 1 s). 200 at once, as 200 participants arriving.
  constexpr int kClients = 200;
  std::vector<int> fds;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (int k = 0; k < kClients; ++k) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd, 0);
    fds.push_back(fd);
    ::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a);  // EINPROGRESS
  }
  // Half a second: far beyond a loopback handshake, well before the first SYN retry.
  int connected = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(500);
  std::vector<bool> done(kClients, false);
  while (connected < kClients && std::chrono::steady_clock::now() < deadline) {
    for (int k = 0; k < kClients; ++k) {
      if (done[k]) continue;
      pollfd p{fds[k], POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof err;
      if (::poll(&p, 1, 0) == 1 && ::getsockopt(fds[k], SOL_SOCKET, SO_ERROR, &err, &len) == 0 &&
          err == 0) {
        done[k] = true;
        ++connected;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(connected, kClients) << "the listen queue held only " << connected
                                 << " connections (kListenBacklog is " << kListenBacklog << ")";
  for (const int fd : fds) ::close(fd);
  std::thread serving([&] { server.run(); });  // accepts (and drops) the closed connections
  httplib::Client c("127.0.0.1", server.port());
  while (!c.Get("/api/trial")) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  server.stop();
  serving.join();
}

}  // namespace
}  // namespace gesturelab::study
