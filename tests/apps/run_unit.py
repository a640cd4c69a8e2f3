#!/usr/bin/python3
"""Starts a systemd service unit's commands the way systemd would, on a
machine where systemd is not PID 1 (containers, CI): the [Service]
Environment= and EnvironmentFile= settings make the environment (nothing is
inherited but PATH), then each ExecStartPre= runs and must succeed, then
ExecStart= is exec'd. Command lines are unquoted and expanded as
systemd.service(5) says: "${VAR}" is replaced by the variable's value, "$$"
is "$" and "%%" is "%". Not emulated: DynamicUser, the sandboxing settings,
Restart=.

  run_unit.py UNIT [--env-file FILE] [--map FROM=TO]... [--dry-run]

--env-file replaces the unit's EnvironmentFile= path (a test's file);
--map rewrites an installed program path to a built one.
Exit: ExecStartPre's failing exit code, or whatever ExecStart exits with."""
import argparse
import os
import re
import shlex
import sys


def parse_unit(path):
    section, entries = None, []
    with open(path) as f:
        lines = f.read().replace("\\\n", " ").splitlines()
    for line in lines:
        line = line.strip()
        if not line or line[0] in "#;":
            continue
        if line.startswith("["):
            section = line.strip("[]")
            continue
        key, _, value = line.partition("=")
        entries.append((section, key.strip(), value.strip()))
    return entries


def read_env_file(path, env):
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line[0] in "#;":
                continue
            key, _, value = line.partition("=")
            env[key.strip()] = value.strip().strip('"')


def expand(command, env):
    # "$$" first, so that "$${X}" stays a literal "${X}" for the shell.
    command = command.replace("$$", "\0")
    command = re.sub(r"\$\{([A-Za-z_][A-Za-z0-9_]*)\}", lambda m: env.get(m.group(1), ""), command)
    return [w.replace("\0", "$").replace("%%", "%") for w in shlex.split(command)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("unit")
    ap.add_argument("--env-file")
    ap.add_argument("--map", action="append", default=[])
    ap.add_argument("--dry-run", action="store_true")
    a = ap.parse_args()
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    for var in ("DISPLAY", "XAUTHORITY"):
        if var in os.environ:
            env[var] = os.environ[var]
    pre, start, env_files = [], None, []
    for section, key, value in parse_unit(a.unit):
        if section != "Service":
            continue
        if key == "Environment":
            for word in shlex.split(value):
                k, _, v = word.partition("=")
                env[k] = v
        elif key == "EnvironmentFile":
            env_files.append(value)
        elif key == "ExecStartPre":
            pre.append(value)
        elif key == "ExecStart":
            start = value
    # Whatever their order in the unit, files override Environment=.
    for value in env_files:
        optional = value.startswith("-")
        path = a.env_file or value.lstrip("-")
        if os.path.exists(path):
            read_env_file(path, env)
        elif not optional:
            sys.exit(f"run_unit.py: EnvironmentFile {path} does not exist")
    if start is None:
        sys.exit("run_unit.py: no ExecStart")
    maps = [m.split("=", 1) for m in a.map]

    def argv(command):
        words = expand(command, env)
        out = []
        for w in words:
            for old, new in maps:
                w = w.replace(old, new)
            out.append(w)
        return out

    if a.dry_run:
        for c in pre + [start]:
            print(shlex.join(argv(c)))
        return 0
    for c in pre:
        pid = os.fork()
        if pid == 0:
            os.execvpe(argv(c)[0], argv(c), env)
        _, status = os.waitpid(pid, 0)
        if os.waitstatus_to_exitcode(status) != 0:
            return os.waitstatus_to_exitcode(status)
    cmd = argv(start)
    os.execvpe(cmd[0], cmd, env)


if __name__ == "__main__":
    sys.exit(main())
