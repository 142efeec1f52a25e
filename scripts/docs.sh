#!/usr/bin/env bash
# Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#
# scripts/docs.sh [BUILD_DIR]
#
# API documentation of the public headers (include/motionslam/**, the /// comments) with Doxygen
# into BUILD_DIR/docs/html (default build/docs/html; open index.html). Installs doxygen when it is
# missing (apt-get, as scripts/setup_deps.sh does). Fails, listing them, when Doxygen warns about
# a public header (a broken command, a \param naming no parameter, a bad reference); members
# without a comment are listed anyway (EXTRACT_ALL) and are not a warning.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:-$root/build}
out=$build_dir/docs
if ! command -v doxygen >/dev/null; then
  echo "docs.sh: installing doxygen"
  sudo=()
  [[ $(id -u) -eq 0 ]] || sudo=(sudo)
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -q --no-install-recommends doxygen
fi
mkdir -p "$out"
version=$(git -C "$root" describe --always --dirty 2>/dev/null || echo unknown)
warnings=$out/warnings.txt
# The configuration lives here, in full: Doxygen's defaults for everything not named.
doxygen - >"$out/doxygen.log" 2>&1 <<CONF || { cat "$out/doxygen.log" >&2; exit 1; }
PROJECT_NAME           = motionslam
PROJECT_NUMBER         = $version
PROJECT_BRIEF          = "RGB-D SLAM for scenes that move"
OUTPUT_DIRECTORY       = $out
INPUT                  = $root/include/motionslam $root/docs/api_mainpage.md
USE_MDFILE_AS_MAINPAGE = $root/docs/api_mainpage.md
FILE_PATTERNS          = *.h *.md
RECURSIVE              = YES
STRIP_FROM_PATH        = $root/include
STRIP_FROM_INC_PATH    = $root/include
FULL_PATH_NAMES        = YES
EXTRACT_ALL            = YES
EXTRACT_STATIC         = YES
HIDE_UNDOC_RELATIONS   = NO
JAVADOC_AUTOBRIEF      = YES
QUIET                  = YES
WARN_IF_UNDOCUMENTED   = NO
WARN_IF_DOC_ERROR      = YES
WARN_NO_PARAMDOC       = NO
WARN_LOGFILE           = $warnings
GENERATE_HTML          = YES
GENERATE_LATEX         = NO
HAVE_DOT               = NO
SEARCHENGINE           = YES
ENABLE_PREPROCESSING   = YES
MACRO_EXPANSION        = NO
EXCLUDE_SYMBOLS        = *detail*
CONF
if [[ -s $warnings ]]; then
  echo "docs.sh: Doxygen warned about the public headers ($(wc -l <"$warnings") lines):" >&2
  cat "$warnings" >&2
  exit 1
fi
echo "docs.sh: $out/html/index.html ($(find "$out/html" -name '*.html' | wc -l) pages, no warnings)"
