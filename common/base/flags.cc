#include "common/base/flags.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <sstream>

#include "common/base/file.h"
#include "common/base/log.h"

namespace mimic {
namespace {

std::string Basename(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

// Config files are small; anything bigger is not one.
constexpr size_t kMaxConfigBytes = 1 << 20;

}  // namespace

Flags::Flags(std::string program, std::string usage, std::string summary)
    : program_(std::move(program)), usage_(std::move(usage)), summary_(std::move(summary)) {
  flags_.push_back({"config", "saved settings, `name = value` lines (`none`: no file)", "FILE",
                    false, "~/.config/mimic/" + Basename(program_) + ".conf",
                    [this](const std::string& text) {
                      config_flag_ = text;
                      return Status::Ok();
                    }});
  flags_.push_back({"log-level", "debug, info, warn, error or off", "LEVEL", false, "info",
                    [this](const std::string& text) {
                      LogLevel level;
                      if (!ParseLogLevel(text, &level)) {
                        return InvalidArgument("--log-level must be debug, info, warn, error or "
                                               "off, got '" + text + "'");
                      }
                      log_level_ = text;
                      return Status::Ok();
                    }});
}

std::string Flags::DefaultConfigPath() const {
  std::string base;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg != nullptr && *xdg == '/') {
    base = xdg;
  } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
    base = std::string(home) + "/.config";
  } else {
    return "";
  }
  return base + "/mimic/" + Basename(program_) + ".conf";
}

Status Flags::ApplyConfig(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string where = origin + ":" + std::to_string(number) + ": ";
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    line = Trim(line);
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      return InvalidArgument(where + "expected `name = value`, got '" + line + "'");
    }
    std::string name = Trim(line.substr(0, eq));
    const std::string value = Trim(line.substr(eq + 1));
    if (name.rfind("--", 0) == 0) name = name.substr(2);
    Flag* flag = Find(name);
    if (flag == nullptr || name == "config") {
      return InvalidArgument(where + "unknown setting '" + name + "' (see --help)");
    }
    std::string v = value;
    if (flag->is_bool) {
      if (v == "true" || v == "on" || v == "yes" || v == "1") {
        v = "true";
      } else if (v == "false" || v == "off" || v == "no" || v == "0") {
        v = "false";
      } else {
        return InvalidArgument(where + name + " expects true or false, got '" + value + "'");
      }
    }
    const Status s = Set(*flag, v);
    if (!s.ok()) return InvalidArgument(where + s.message());
  }
  return Status::Ok();
}

void Flags::AddString(const std::string& name, std::string* value, const std::string& help,
                      const std::string& value_name) {
  flags_.push_back({name, help, value_name, false, value->empty() ? "" : *value,
                    [value](const std::string& text) {
                      *value = text;
                      return Status::Ok();
                    }});
}

void Flags::AddInt(const std::string& name, int64_t* value, const std::string& help,
                   const std::string& value_name) {
  flags_.push_back({name, help, value_name, false, std::to_string(*value),
                    [value, name](const std::string& text) {
                      errno = 0;
                      char* end = nullptr;
                      const long long v = std::strtoll(text.c_str(), &end, 10);
                      if (text.empty() || *end != '\0' || errno == ERANGE) {
                        return InvalidArgument("--" + name + " expects an integer, got '" +
                                               text + "'");
                      }
                      *value = v;
                      return Status::Ok();
                    }});
}

void Flags::AddDouble(const std::string& name, double* value, const std::string& help,
                      const std::string& value_name) {
  std::ostringstream def;
  def << *value;
  flags_.push_back({name, help, value_name, false, def.str(),
                    [value, name](const std::string& text) {
                      errno = 0;
                      char* end = nullptr;
                      const double v = std::strtod(text.c_str(), &end);
                      if (text.empty() || *end != '\0' || errno == ERANGE || v != v) {
                        return InvalidArgument("--" + name + " expects a number, got '" + text +
                                               "'");
                      }
                      *value = v;
                      return Status::Ok();
                    }});
}

void Flags::AddBool(const std::string& name, bool* value, const std::string& help) {
  flags_.push_back({name, help, "", true, *value ? "on" : "off",
                    [value](const std::string& text) {
                      *value = text == "true";
                      return Status::Ok();
                    }});
}

void Flags::AddList(const std::string& name, std::vector<std::string>* values,
                    const std::string& help, const std::string& value_name) {
  flags_.push_back({name, help + " (repeatable)", value_name, false, "",
                    [values](const std::string& text) {
                      values->push_back(text);
                      return Status::Ok();
                    }});
}

void Flags::AllowPositional(std::vector<std::string>* values, const std::string& value_name) {
  positional_ = values;
  positional_name_ = value_name;
}

Flags::Flag* Flags::Find(const std::string& name) {
  for (auto& f : flags_) {
    if (f.name == name) return &f;
  }
  return nullptr;
}

Status Flags::Set(Flag& flag, const std::string& value) {
  flag.given = true;
  return flag.set(value);
}

bool Flags::Given(const std::string& name) const {
  for (const auto& f : flags_) {
    if (f.name == name) return f.given;
  }
  MIMIC_CHECK(false && "Flags::Given: no such flag");
  return false;
}

Status Flags::Parse(int argc, const char* const* argv) {
  // The config file goes first so the command line overrides it; --help
  // wins over a broken config file.
  std::string config;
  bool config_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_requested_ = true;
      return Status::Ok();
    }
    if (arg == "--version") {
      version_requested_ = true;
      return Status::Ok();
    }
    if (arg == "--") break;
    if (arg == "--config" && i + 1 < argc) {
      config = argv[++i];
      config_given = true;
    } else if (arg.rfind("--config=", 0) == 0) {
      config = arg.substr(9);
      config_given = true;
    }
  }
  if (!config_given) config = DefaultConfigPath();
  config_path_.clear();
  if (!config.empty() && config != "none") {
    std::error_code ec;
    const bool exists = std::filesystem::exists(config, ec);
    if (config_given || exists) {
      auto text = ReadFile(config, kMaxConfigBytes);
      if (!text.ok()) return InvalidArgument("--config: " + text.status().message());
      MIMIC_RETURN_IF_ERROR(ApplyConfig(*text, config));
      config_path_ = config;
    }
  }
  MIMIC_RETURN_IF_ERROR(ParseArgs(argc, argv));
  if (!log_level_.empty()) {
    LogLevel level = LogLevel::kInfo;
    ParseLogLevel(log_level_, &level);
    SetLogLevel(level);
  }
  return Status::Ok();
}

Status Flags::ParseArgs(int argc, const char* const* argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      help_requested_ = true;
      return Status::Ok();
    }
    if (arg == "--version") {
      version_requested_ = true;
      return Status::Ok();
    }
    if (arg.rfind("--", 0) != 0 || arg == "--") {
      if (positional_ != nullptr && arg != "--") {
        positional_->push_back(arg);
        continue;
      }
      return InvalidArgument("unexpected argument '" + arg + "' (see --help)");
    }
    std::string name = arg.substr(2);
    std::string value;
    bool has_value = false;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      has_value = true;
    }
    Flag* flag = Find(name);
    if (flag == nullptr && name.rfind("no-", 0) == 0) {
      Flag* negated = Find(name.substr(3));
      if (negated != nullptr && negated->is_bool && !has_value) {
        MIMIC_RETURN_IF_ERROR(Set(*negated, "false"));
        continue;
      }
    }
    if (flag == nullptr) return InvalidArgument("unknown flag '--" + name + "' (see --help)");
    if (flag->name == "config" && !has_value && i + 1 >= argc) {
      return InvalidArgument("--config needs a value");
    }
    if (flag->is_bool) {
      if (has_value && value != "true" && value != "false") {
        return InvalidArgument("--" + name + " takes no value (use --" + name + " or --no-" +
                               name + ")");
      }
      MIMIC_RETURN_IF_ERROR(Set(*flag, has_value ? value : "true"));
      continue;
    }
    if (!has_value) {
      if (i + 1 >= argc) return InvalidArgument("--" + name + " needs a value");
      value = argv[++i];
    }
    MIMIC_RETURN_IF_ERROR(Set(*flag, value));
  }
  return Status::Ok();
}

std::string Flags::Usage() const {
  std::ostringstream out;
  out << "Usage: " << program_ << " " << usage_ << "\n\n" << summary_ << "\n\nOptions:\n";
  // One column for every help text: as wide as the longest flag up to
  // kMaxLeft; a longer flag puts its text on the next line, in the column.
  constexpr size_t kMaxLeft = 34;
  auto left_of = [](const Flag& f) {
    std::string left = "  --" + f.name;
    if (f.is_bool) left += ", --no-" + f.name;
    if (!f.value_name.empty()) left += " " + f.value_name;
    return left;
  };
  size_t column = std::string("  --version").size();
  for (const auto& f : flags_) {
    const size_t n = left_of(f).size();
    if (n <= kMaxLeft) column = std::max(column, n);
  }
  column += 2;
  auto row = [&](const std::string& left, const std::string& text) {
    out << left;
    if (left.size() + 1 > column) {
      out << "\n" << std::string(column, ' ');
    } else {
      out << std::string(column - left.size(), ' ');
    }
    out << text << "\n";
  };
  for (const auto& f : flags_) {
    std::string text = f.help;
    // A default of -1 or "" means "not set": say nothing rather than show it.
    if (!f.default_text.empty() && f.default_text != "-1") {
      text += " [default: " + f.default_text + "]";
    }
    row(left_of(f), text);
  }
  row("  --help", "show this help and exit");
  row("  --version", "show the version and exit");
  out << "\nExit codes: 0 success, 1 runtime failure, 2 usage error, 130 interrupted.\n";
  return out.str();
}

int RunMain(Flags& flags, int argc, const char* const* argv,
            const std::function<StatusOr<int>()>& body) {
  SetLogProgramName(Basename(flags.program()));
  const Status parsed = flags.Parse(argc, argv);
  if (!parsed.ok()) {
    std::fprintf(stderr, "%s: error: %s\n", flags.program().c_str(), parsed.message().c_str());
    return kExitUsage;
  }
  if (flags.help_requested()) {
    std::fputs(flags.Usage().c_str(), stdout);
    return kExitOk;
  }
  if (flags.version_requested()) {
    std::printf("%s %s\n", Basename(flags.program()).c_str(), MIMIC_VERSION);
    return kExitOk;
  }
  try {
    StatusOr<int> result = body();
    if (!result.ok()) {
      const bool usage = result.status().code() == StatusCode::kInvalidArgument;
      std::fprintf(stderr, "%s: error: %s\n", flags.program().c_str(),
                   result.status().message().c_str());
      return usage ? kExitUsage : kExitFailure;
    }
    return *result;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", flags.program().c_str(), e.what());
    return kExitFailure;
  }
}

}  // namespace mimic
