#!/usr/bin/env python3
"""Checks that no Catch2 TEST_CASE name in tests/test_*.cpp contains a ';'.

catch_discover_tests hands the names to CMake as a list, so a ';' splits a name into pieces
that match no test case, and ctest then "passes" each piece without running anything (Catch2 v2
exits 0 when no test matches). Run by tests/CMakeLists.txt at configure time.

Usage: check_test_names.py [--fix] FILE...   (--fix replaces ';' in the names by ',')
Exit status 1 (with one line per offending name) when a name has a ';' and --fix is not given.
"""
import re
import sys


def names(text):
    """(start, end) spans of the string literals that make up each TEST_CASE name."""
    for m in re.finditer(r'\bTEST_CASE\s*\(', text):
        i = m.end()
        spans = []
        while True:
            while i < len(text) and text[i] in ' \t\r\n':
                i += 1
            if i >= len(text) or text[i] != '"':
                break
            j = i + 1
            while text[j] != '"':
                j += 2 if text[j] == '\\' else 1
            spans.append((i, j + 1))
            i = j + 1
        yield spans


def main(argv):
    fix = '--fix' in argv
    files = [a for a in argv if a != '--fix']
    bad = 0
    for f in files:
        text = open(f, encoding='utf-8').read()
        out = list(text)
        for spans in names(text):
            name = ''.join(text[a + 1:b - 1] for a, b in spans)
            if ';' not in name:
                continue
            if fix:
                for a, b in spans:
                    for k in range(a, b):
                        if out[k] == ';':
                            out[k] = ','
            else:
                line = text.count('\n', 0, spans[0][0]) + 1
                print(f"{f}:{line}: a TEST_CASE name with ';' (ctest would not run it): {name}")
                bad += 1
        if fix:
            open(f, 'w', encoding='utf-8').write(''.join(out))
    return 1 if bad else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
