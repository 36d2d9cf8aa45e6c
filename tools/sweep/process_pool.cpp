#include "process_pool.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <map>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

extern char** environ;

namespace rolldem {

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void request_stop(int) { g_stop = 1; }

std::vector<char*> c_argv(const std::vector<std::string>& argv) {
  std::vector<char*> out;
  for (const std::string& a : argv) out.push_back(const_cast<char*>(a.c_str()));
  out.push_back(nullptr);
  return out;
}

int exit_code_of(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : WIFSIGNALED(status) ? 128 + WTERMSIG(status) : 1;
}

pid_t spawn(const std::vector<std::string>& argv, posix_spawn_file_actions_t* actions) {
  pid_t pid = -1;
  std::vector<char*> args = c_argv(argv);
  if (posix_spawn(&pid, args[0], actions, nullptr, args.data(), environ) != 0) return -1;
  return pid;
}

// SIGINT and SIGTERM set g_stop (and interrupt waitpid) while it lives.
class StopSignals {
 public:
  StopSignals() {
    g_stop = 0;
    struct sigaction on{};
    on.sa_handler = request_stop;
    sigemptyset(&on.sa_mask);
    sigaction(SIGINT, &on, &old_int_);
    sigaction(SIGTERM, &on, &old_term_);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_{}, old_term_{};
};

}  // namespace

bool run_jobs(const std::vector<Job>& jobs, int parallel,
              const std::function<void(std::size_t, const JobResult&)>& done) {
  using Clock = std::chrono::steady_clock;
  const StopSignals signals;
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  while (!g_stop && (next < jobs.size() || !running.empty())) {
    while (!g_stop && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      const Job& job = jobs[next];
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
      const auto start = Clock::now();
      const pid_t pid = spawn(job.argv, &actions);
      posix_spawn_file_actions_destroy(&actions);
      if (pid < 0) done(next, {127, 0.0});
      else running[pid] = {next, start};
      ++next;
    }
    if (running.empty()) continue;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) continue;  // EINTR: a stop request, seen by the loop
    const auto found = running.find(pid);
    if (found == running.end()) continue;
    const auto [index, start] = found->second;
    running.erase(found);
    done(index, {exit_code_of(status), std::chrono::duration<double>(Clock::now() - start).count()});
  }
  if (!g_stop) return true;
  for (const auto& entry : running) ::kill(entry.first, SIGTERM);
  for (const auto& entry : running) {
    int status = 0;
    while (::waitpid(entry.first, &status, 0) < 0 && errno == EINTR) {
    }
  }
  return false;
}

Captured run_captured(const std::vector<std::string>& argv) {
  int out_pipe[2], err_pipe[2];
  if (::pipe(out_pipe) != 0) return {127, "", "pipe failed"};
  if (::pipe(err_pipe) != 0) {
    ::close(out_pipe[0]);
    ::close(out_pipe[1]);
    return {127, "", "pipe failed"};
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], STDERR_FILENO);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) posix_spawn_file_actions_addclose(&actions, fd);
  const pid_t pid = spawn(argv, &actions);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  Captured result;
  // Both pipes drained together, so that neither fills up and blocks the child.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_pipes = 2;
  while (open_pipes > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = ::read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_pipes;
      }
    }
  }
  for (const pollfd& p : fds)
    if (p.fd >= 0) ::close(p.fd);
  if (pid < 0) return {127, "", "cannot start " + argv.front()};
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.exit_code = exit_code_of(status);
  return result;
}

}  // namespace rolldem
