// server.log_format (config/server.yaml; docs/operations.md): how fleetslam-server writes its log. `text` is
// spdlog's line; `json` is one JSON object per line for log shippers (Loki, Elasticsearch, journald's JSON
// export), with the keys
//   time     ISO 8601 in UTC with microseconds, "2026-12-22T10:44:24.123456Z"
//   level    trace | debug | info | warning | error | critical
//   logger   the logger's name ("fleetslam-server")
//   message  the text, escaped as JSON (invalid UTF-8 replaced by U+FFFD)
//   thread   the OS thread id
#pragma once

#include <memory>
#include <string>

#include <spdlog/formatter.h>

namespace fleetslam {

class JsonLogFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override;
  std::unique_ptr<spdlog::formatter> clone() const override;
};

// Makes the default logger "fleetslam-server" (on standard output, as before) and gives it the format
// (`text` or `json`, checked by the configuration's parser) and `level`.
void ConfigureServerLog(const std::string& log_format, const std::string& level);

}  // namespace fleetslam
