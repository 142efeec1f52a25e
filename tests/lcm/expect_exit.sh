#!/bin/sh
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
# expect_exit.sh CODE REGEX COMMAND...: runs COMMAND, passes when it exits with CODE and its
# output (stdout and stderr) matches the extended regular expression REGEX.
code=$1 regex=$2
shift 2
out=$("$@" 2>&1)
rc=$?
printf '%s\n' "$out"
[ "$rc" -eq "$code" ] || { echo "expect_exit: exit code $rc, expected $code"; exit 1; }
printf '%s\n' "$out" | grep -Eq -- "$regex" || { echo "expect_exit: no match for '$regex'"; exit 1; }
