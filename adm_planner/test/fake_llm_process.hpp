#pragma once

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "adm/planner/llm_transport.hpp"

namespace adm::planner::testing {

/// Runs adm_llm.fake_server (the loopback server the Python tests use) as a child process.
class FakeLlmProcess {
 public:
  explicit FakeLlmProcess(int port) : base_url_("http://127.0.0.1:" + std::to_string(port)) {
    const std::string command = "PYTHONPATH=" + std::string(ADM_SOURCE_DIR) +
                                "/adm_planner /usr/bin/python3 -m adm_llm.fake_server --port " +
                                std::to_string(port) + " > /dev/null 2>&1 & echo $!";
    if (FILE* pipe = popen(command.c_str(), "r")) {
      if (std::fscanf(pipe, "%d", &pid_) != 1) pid_ = 0;
      pclose(pipe);
    }
    for (int i = 0; i < 100 && !control("{}"); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ~FakeLlmProcess() {
    if (pid_ > 0) std::system(("kill " + std::to_string(pid_)).c_str());
  }
  FakeLlmProcess(const FakeLlmProcess&) = delete;
  FakeLlmProcess& operator=(const FakeLlmProcess&) = delete;

  /// POST /control (script of behaviours); true when the server answered.
  bool control(const std::string& json) const {
    LlmConfig config;
    config.timeout = 1.0;
    const LlmClient client(config, JsonSchema(nlohmann::json::object()), "", "");
    return client.post(base_url_ + "/control", json).status == 200;
  }
  const std::string& baseUrl() const { return base_url_; }

 private:
  std::string base_url_;
  int pid_ = 0;
};

}  // namespace adm::planner::testing
