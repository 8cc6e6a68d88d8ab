// The logger interface injected into stages: libraries never print, they report through this.
#pragma once

#include <string_view>

namespace anatomesh {

enum class LogLevel { kDebug, kInfo, kWarning };

class Logger {
 public:
  virtual ~Logger() = default;
  virtual void log(LogLevel level, std::string_view message) const = 0;

  void debug(std::string_view message) const { log(LogLevel::kDebug, message); }
  void info(std::string_view message) const { log(LogLevel::kInfo, message); }
  void warning(std::string_view message) const { log(LogLevel::kWarning, message); }
};

// Discards everything; the default for stages called without a logger.
class NullLogger final : public Logger {
 public:
  void log(LogLevel, std::string_view) const override {}
};

const Logger& null_logger();

}  // namespace anatomesh
