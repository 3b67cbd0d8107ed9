#include "campaign/pool.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <thread>

extern char** environ;

namespace aerondt::campaign {

namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  const Job* job = nullptr;
  pid_t pid = -1;
  Clock::time_point start;
  bool killed = false;
};

/// Starts the job; pid or -1 with `error` set.
pid_t spawn(const Job& job, std::string& error) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  // Own process group (so a timeout kills everything the run started), the
  // default signal handling and an empty mask (not the campaign's).
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);
  sigset_t all, none;
  sigfillset(&all);
  sigemptyset(&none);
  posix_spawnattr_setsigdefault(&attr, &all);
  posix_spawnattr_setsigmask(&attr, &none);

  std::vector<std::string> env_store;
  for (char** e = environ; *e; ++e) env_store.emplace_back(*e);
  for (const auto& e : job.env) env_store.push_back(e);
  std::vector<char*> envp, argv;
  for (auto& e : env_store) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = job.argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, &attr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) {
    error = std::string("cannot start ") + job.argv.front() + ": " + std::strerror(rc);
    return -1;
  }
  return pid;
}

}  // namespace

void runPool(const std::vector<Job>& jobs, int parallel, double timeout_s,
             const std::function<void(const Job&, const ProcessOutcome&)>& done,
             const std::function<bool()>& stop, const std::function<void()>& tick) {
  std::deque<const Job*> pending;
  for (const auto& j : jobs) pending.push_back(&j);
  std::vector<Running> running;
  const auto timeout = std::chrono::duration<double>(timeout_s);
  while (!pending.empty() || !running.empty()) {
    if (stop && stop()) {
      for (auto& r : running) ::kill(-r.pid, SIGKILL);
      for (auto& r : running) ::waitpid(r.pid, nullptr, 0);
      return;
    }
    while (!pending.empty() && static_cast<int>(running.size()) < std::max(parallel, 1)) {
      const Job* j = pending.front();
      pending.pop_front();
      std::string error;
      const auto t0 = Clock::now();
      const pid_t pid = spawn(*j, error);
      if (pid < 0) {
        ProcessOutcome o;
        o.error = error;
        done(*j, o);
        continue;
      }
      running.push_back({j, pid, t0, false});
    }
    bool any = false;
    for (std::size_t i = 0; i < running.size();) {
      Running& r = running[i];
      int status = 0;
      const pid_t w = ::waitpid(r.pid, &status, WNOHANG);
      const auto now = Clock::now();
      if (w == 0) {
        if (!r.killed && timeout_s > 0 && now - r.start > timeout) {
          ::kill(-r.pid, SIGKILL);  // the whole group: the run and whatever it started
          r.killed = true;
        }
        ++i;
        continue;
      }
      any = true;
      ::kill(-r.pid, SIGKILL);  // leftovers of the group, if any
      ProcessOutcome o;
      o.wall_s = std::chrono::duration<double>(now - r.start).count();
      if (w < 0) {
        o.error = std::string("waitpid: ") + std::strerror(errno);
      } else if (r.killed) {
        o.timed_out = true;
        o.signal = SIGKILL;
        o.exit_code = kTimeoutExitCode;
      } else if (WIFSIGNALED(status)) {
        o.signal = WTERMSIG(status);
        o.exit_code = 128 + o.signal;
      } else {
        o.exit_code = WEXITSTATUS(status);
      }
      const Job* j = r.job;
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      done(*j, o);
    }
    if (tick) tick();
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace aerondt::campaign
