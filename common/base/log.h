// Logging: one line per event on stderr, "[mimic-send 12.345 I] message",
// the time in seconds since the program started, or since the time in
// MIMIC_LOG_EPOCH_US (the monotonic clock's microseconds) when that is set:
// a program that starts others (mimic-call) shares its clock with them
// through ShareLogClock(), so all their lines read on one clock.
// The level comes from SetLogLevel (apps wire it to --log-level) or the
// MIMIC_LOG environment variable (debug, info, warn, error). Status lines
// meant for the user (connected, peer lost, bitrate) are kInfo.
//
// Thread-safety: safe from any thread; each line is written with one call.
#pragma once

#include <cstdarg>
#include <string>

namespace mimic {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarn = 2, kError = 3, kOff = 4 };

void SetLogLevel(LogLevel level);
LogLevel GetLogLevel();
// Parses "debug" | "info" | "warn" | "error" | "off"; false if unknown.
bool ParseLogLevel(const std::string& text, LogLevel* level);
// The program name shown in every line (apps set argv[0]'s basename).
void SetLogProgramName(const std::string& name);
const std::string& LogProgramName();

void Log(LogLevel level, const char* format, ...) __attribute__((format(printf, 2, 3)));

// Sets MIMIC_LOG_EPOCH_US to this process's log origin, for its children.
void ShareLogClock();

}  // namespace mimic

#define MIMIC_LOG_DEBUG(...) ::mimic::Log(::mimic::LogLevel::kDebug, __VA_ARGS__)
#define MIMIC_LOG_INFO(...) ::mimic::Log(::mimic::LogLevel::kInfo, __VA_ARGS__)
#define MIMIC_LOG_WARN(...) ::mimic::Log(::mimic::LogLevel::kWarn, __VA_ARGS__)
#define MIMIC_LOG_ERROR(...) ::mimic::Log(::mimic::LogLevel::kError, __VA_ARGS__)
