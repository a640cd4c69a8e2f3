#include "common/base/log.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>

namespace mimic {
namespace {

LogLevel InitialLevel() {
  LogLevel level = LogLevel::kInfo;
  if (const char* env = std::getenv("MIMIC_LOG")) ParseLogLevel(env, &level);
  return level;
}

std::atomic<LogLevel>& Level() {
  static std::atomic<LogLevel> level{InitialLevel()};
  return level;
}

std::string& ProgramName() {
  static std::string name = "mimic";
  return name;
}

const auto kStart = std::chrono::steady_clock::now();

}  // namespace

void SetLogLevel(LogLevel level) { Level().store(level); }
LogLevel GetLogLevel() { return Level().load(); }

bool ParseLogLevel(const std::string& text, LogLevel* level) {
  static const struct { const char* name; LogLevel level; } kLevels[] = {
      {"debug", LogLevel::kDebug}, {"info", LogLevel::kInfo}, {"warn", LogLevel::kWarn},
      {"error", LogLevel::kError}, {"off", LogLevel::kOff}};
  for (const auto& l : kLevels) {
    if (text == l.name) {
      *level = l.level;
      return true;
    }
  }
  return false;
}

void SetLogProgramName(const std::string& name) { ProgramName() = name; }
const std::string& LogProgramName() { return ProgramName(); }

void Log(LogLevel level, const char* format, ...) {
  if (level < GetLogLevel()) return;
  static const char kTag[] = {'D', 'I', 'W', 'E', '-'};
  char message[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(message, sizeof(message), format, args);
  va_end(args);
  const double t =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count();
  char line[1200];
  std::snprintf(line, sizeof(line), "[%s %.3f %c] %s\n", ProgramName().c_str(), t,
                kTag[static_cast<int>(level)], message);
  std::fputs(line, stderr);
}

}  // namespace mimic
