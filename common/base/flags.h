// Flags: the command-line parser every Mimic program uses, so that all of
// them behave alike: `--help` prints usage and exits 0; an unknown flag, a
// missing value or a malformed number is one error line and exit code 2.
//
// Flags take the form `--name value` or `--name=value`; booleans are
// `--name` / `--no-name`; a repeatable flag (AddList) collects every use.
//
// Every program also gets two built-in flags:
//   --log-level LEVEL  debug, info, warn, error or off (SetLogLevel).
//   --config FILE      saved settings, read before the command line so the
//                      command line wins. Without --config, the file
//                      $XDG_CONFIG_HOME/mimic/PROGRAM.conf (default
//                      ~/.config/mimic/PROGRAM.conf) is read if it exists;
//                      `--config none` reads no file. The format is one
//                      `name = value` a line, `name` a flag without its
//                      dashes, `#` starts a comment; a boolean takes
//                      true/false (or on/off, yes/no); a repeatable flag
//                      collects every line and then the command line's uses.
//                      A bad line is a usage error naming FILE:LINE.
//
// Exit codes shared by all programs (docs/exit-codes.md):
//   0 success, 1 runtime failure (bad file, device, network), 2 usage error,
//   130 interrupted by SIGINT after a clean shutdown.
//
// Thread-safety: not thread-safe; used once, at start-up, on main's thread
// (Parse sets the process-wide log level).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/base/status.h"

namespace mimic {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInterrupted = 130;

class Flags {
 public:
  // `summary` is the paragraph under the usage line; `usage` the synopsis
  // after the program name, e.g. "[options] --video FILE".
  Flags(std::string program, std::string usage, std::string summary);
  // The built-in flags point into this object.
  Flags(const Flags&) = delete;
  Flags& operator=(const Flags&) = delete;

  void AddString(const std::string& name, std::string* value, const std::string& help,
                 const std::string& value_name = "TEXT");
  void AddInt(const std::string& name, int64_t* value, const std::string& help,
              const std::string& value_name = "N");
  void AddDouble(const std::string& name, double* value, const std::string& help,
                 const std::string& value_name = "X");
  void AddBool(const std::string& name, bool* value, const std::string& help);
  void AddList(const std::string& name, std::vector<std::string>* values,
               const std::string& help, const std::string& value_name = "TEXT");
  // Words that are not flags; without this, a stray word is a usage error.
  void AllowPositional(std::vector<std::string>* values, const std::string& value_name);

  // Parses argv[1..] after the config file (see above). On `--help`, sets
  // help_requested() and returns OK without parsing further or reading the
  // config file. Applies --log-level.
  Status Parse(int argc, const char* const* argv);
  bool help_requested() const { return help_requested_; }
  // --version (like --help: nothing else is parsed; RunMain prints
  // "PROGRAM VERSION" and exits 0).
  bool version_requested() const { return version_requested_; }
  // After Parse: whether the command line or the config file set the flag
  // `name` (a flag left at its default was not given). `name` must be a
  // flag of this object.
  bool Given(const std::string& name) const;

  // Applies `name = value` lines; `origin` names the text in errors.
  Status ApplyConfig(const std::string& text, const std::string& origin);
  // The config file read by the last Parse ("" if none) and the log level
  // given ("" if none; for programs that start others and pass it on).
  const std::string& config_path() const { return config_path_; }
  const std::string& log_level() const { return log_level_; }
  // The default config file: $XDG_CONFIG_HOME or ~/.config, /mimic/PROGRAM.conf.
  std::string DefaultConfigPath() const;

  std::string Usage() const;
  const std::string& program() const { return program_; }

 private:
  struct Flag {
    std::string name;
    std::string help;
    std::string value_name;
    bool is_bool = false;
    std::string default_text;
    std::function<Status(const std::string&)> set;
    bool given = false;
  };
  Flag* Find(const std::string& name);
  // Sets `flag` from `value` and marks it given.
  static Status Set(Flag& flag, const std::string& value);
  Status ParseArgs(int argc, const char* const* argv);


  std::string program_, usage_, summary_;
  std::vector<Flag> flags_;
  std::vector<std::string>* positional_ = nullptr;
  std::string positional_name_;
  bool help_requested_ = false;
  bool version_requested_ = false;
  std::string config_flag_;
  std::string config_path_;
  std::string log_level_;  // "" = not given (MIMIC_LOG or info)
};

// The shared shape of main(): parse flags (help → exit 0, usage error →
// "PROGRAM: error: ..." and exit 2), then run `body`; a failed Status or an
// escaped exception becomes one "PROGRAM: error: ..." line and exit 1. The
// body may return an exit code of its own through the int it returns.
int RunMain(Flags& flags, int argc, const char* const* argv,
            const std::function<StatusOr<int>()>& body);

}  // namespace mimic
