#include "campaign/pool.hpp"

#include "campaign/spawn.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <thread>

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
  return spawnProcess({job.argv, job.log_path, job.env, true}, error);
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
