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

// A parent's origin when it gave one (and it is not in the future).
std::chrono::steady_clock::time_point LogStart() {
  const auto now = std::chrono::steady_clock::now();
  const char* env = std::getenv("MIMIC_LOG_EPOCH_US");
  if (env == nullptr || *env == '\0') return now;
  char* end = nullptr;
  const long long us = std::strtoll(env, &end, 10);
  const std::chrono::steady_clock::time_point t{std::chrono::microseconds(us)};
  if (*end != '\0' || us <= 0 || t > now) return now;
  return t;
}

const auto kStart = LogStart();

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

void ShareLogClock() {
  const long long us =
      std::chrono::duration_cast<std::chrono::microseconds>(kStart.time_since_epoch()).count();
  ::setenv("MIMIC_LOG_EPOCH_US", std::to_string(us).c_str(), 1);
}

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
