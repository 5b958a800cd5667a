// The built `rewardaudit serve` as a child process: start on a free port (parsing the
// "listening on" line), SIGTERM, SIGKILL. Used by the restart tests.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

namespace ra::service::testing {

class ServerProcess {
 public:
  ServerProcess(const std::string& db, const std::string& log, std::vector<std::string> extra = {}) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], 1);
      close(fds[0]);
      FILE* err = std::fopen(log.c_str(), "a");
      if (err) dup2(fileno(err), 2);
      std::vector<std::string> args = {RA_REWARDAUDIT_BIN, "serve", "--db", db, "--port", "0",
                                       "--host", "127.0.0.1", "--job-threads", "1"};
      args.insert(args.end(), extra.begin(), extra.end());
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(argv[0], argv.data());
      _exit(127);
    }
    close(fds[1]);
    FILE* out = fdopen(fds[0], "r");
    char line[256] = {};
    if (out && std::fgets(line, sizeof line, out)) {
      const std::string s(line);
      const auto colon = s.rfind(':');
      if (s.starts_with("listening on") && colon != std::string::npos) port_ = std::stoi(s.substr(colon + 1));
    }
    if (out) std::fclose(out);
  }
  ~ServerProcess() {
    if (pid_ > 0 && !exited_) Kill();
  }

  int port() const { return port_; }
  // SIGTERM and wait; returns the exit status (-1 on a signal death).
  int Terminate() { return Stop(SIGTERM); }
  int Kill() { return Stop(SIGKILL); }

 private:
  int Stop(int sig) {
    if (pid_ <= 0 || exited_) return -1;
    kill(pid_, sig);
    int status = 0;
    waitpid(pid_, &status, 0);
    exited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  pid_t pid_ = -1;
  int port_ = 0;
  bool exited_ = false;
};

}  // namespace ra::service::testing
