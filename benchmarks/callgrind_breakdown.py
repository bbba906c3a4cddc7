#!/usr/bin/env python3
"""Splits one callgrind run of a CVODE path of acuav_callgrind_driver by component.

  usage: callgrind_breakdown.py TREE_FILE [STEPS]
where TREE_FILE is the output of `callgrind_annotate --tree=caller --inclusive=yes
--threshold=100 callgrind.out` (benchmarks/callgrind_breakdown.sh makes it). The components are
disjoint parts of CVode()'s inclusive cost, taken from the call edges:

  RHS (integrator)       acuav's rhsTrampoline, called from CVODE's step / Newton iteration
  RHS (DQ Jacobian)      acuav's rhsTrampoline, called from cvLsDenseDQJac
  exact Jacobian         acuav's jacobianTrampoline (CvodeJacobian::kExact)
  DQ Jacobian overhead   cvLsDenseDQJac without its RHS calls
  dense LU factor        SUNLinSolSetup (SUNDlsMat_denseGETRF on the 20x20 Newton matrix)
  dense LU solves        SUNLinSolSolve (SUNDlsMat_denseGETRS)
  Newton matrix          SUNMatCopy + SUNMatScaleAddI (saved Jacobian, M = I - gamma J)
  N_Vector operations    N_V* called by CVODE's own code (not by the parts above)
  CVODE logic            the rest of CVode(): steps, error tests, Nordsieck array, ...
"""
import re
import sys


def parse(path):
    """function name -> (inclusive cost, {caller name: (cost, calls)})"""
    funcs = {}
    callers = {}
    line_re = re.compile(r"^\s*([\d,]+)\s+\([^)]*\)\s+([<*])\s+(.*)$")
    for line in open(path, errors="replace"):
        m = line_re.match(line)
        if not m:
            if not line.strip():
                callers = {}
            continue
        cost = int(m.group(1).replace(",", ""))
        kind, rest = m.group(2), m.group(3)
        if kind == "<":
            cm = re.match(r"(.*?) \(([\d,]+)x\)", rest)
            if cm:
                callers[short(cm.group(1))] = (cost, int(cm.group(2).replace(",", "")))
        else:
            name = short(re.sub(r" \[[^\]]*\]$", "", rest))
            funcs[name] = (cost, dict(callers))
            callers = {}
    return funcs


def short(name):
    """'???:acuav::X<...>::f(args)' -> 'f' style key: the function name without file and args."""
    name = re.sub(r"^[^:]*\.(?:hpp|cpp|h|c):", "", name)
    name = re.sub(r"^\?\?\?:", "", name)
    base = re.sub(r"\(.*$", "", name)
    return base.split("::")[-1] if "acuav" in base else base


def main():
    funcs = parse(sys.argv[1])
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    inc = lambda f: funcs.get(f, (0, {}))[0]
    total = inc("CVode")
    rhs = funcs.get("rhsTrampoline", (0, {}))
    rhs_dq = rhs[1].get("cvLsDenseDQJac", (0, 0))[0]
    rows = [
        ("RHS (integrator)", rhs[0] - rhs_dq),
        ("RHS (DQ Jacobian)", rhs_dq),
        ("exact Jacobian", inc("jacobianTrampoline")),
        ("DQ Jacobian overhead", inc("cvLsDenseDQJac") - rhs_dq),
        ("dense LU factor", inc("SUNLinSolSetup")),
        ("dense LU solves", inc("SUNLinSolSolve")),
        ("Newton matrix", inc("SUNMatCopy") + inc("SUNMatScaleAddI")),
    ]
    excluded = ("SUNLinSol", "SUNMat", "SUNDlsMat", "cvLsDenseDQJac", "N_V", "rhsTrampoline",
                "jacobianTrampoline", "integrate")
    nvec = 0
    for name, (cost, cs) in funcs.items():
        if re.fullmatch(r"N_V[A-Z][A-Za-z]*", name):
            for caller, (c, _) in cs.items():
                if not caller.startswith(excluded) and "acuav" not in caller:
                    nvec += c
    rows.append(("N_Vector operations", nvec))
    rows.append(("CVODE logic", total - sum(c for _, c in rows)))
    print(f"{'component':24s} {'Ir':>13s} {'share':>7s}" + (f" {'Ir/step':>9s}" if steps else ""))
    for name, c in rows + [("CVode() total", total)]:
        line = f"{name:24s} {c:13,d} {100.0 * c / total if total else 0:6.1f}%"
        if steps:
            line += f" {c / steps:9.0f}"
        print(line)


if __name__ == "__main__":
    main()
