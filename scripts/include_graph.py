#!/usr/bin/env python3
"""The layers of include/modalkin and the include arrows between them.

    python3 scripts/include_graph.py            write docs/architecture.md (the diagram)
    python3 scripts/include_graph.py --check    fail on an arrow from a lower layer to a higher one (or
                                                between two folders of one layer), a header of more than
                                                MAX_LINES lines outside generated/, or a stale diagram

A header may include headers of its own folder and of folders in lower layers only.
"""
import pathlib
import re
import sys
from collections import Counter

ROOT = pathlib.Path(__file__).resolve().parent.parent
INCLUDE = ROOT / "include" / "modalkin"
DOC = ROOT / "docs" / "architecture.md"
MAX_LINES = 250

# Lowest first; folders on one line are one layer and do not include one another.
LAYERS = [
    ["core"],
    ["generated", "shape"],
    ["models"],
    ["kinds"],
    ["arm"],
    ["kinematics"],
    ["ik", "dynamics", "sensing"],
    ["batch", "analysis", "io", "calibration", "effort"],
    ["paper"],
]
ROLE = {
    "core": "status, xi and JointFrame, configuration, section elements, validation",
    "generated": "the SymPy-generated mode shape functions (never edited by hand)",
    "shape": "conversions between shape parameters, actuator layouts, ZXZ angles",
    "models": "section models and the model contract (model.hpp)",
    "kinds": "section kinds and the kind contract (kind.hpp)",
    "arm": "the arm as data, the arm contract, the feasible set, RoutedArm",
    "kinematics": "pose, Jacobians, pose derivatives, backbone; the workspace",
    "ik": "position and pose IK (NLopt), options and results",
    "dynamics": "physical parameters, equations of motion, energies, integrators (ArmDynamics)",
    "sensing": "shape sensing: tracker observations read back as joints, with covariance and fit checks",
    "calibration": "calibration: an arm's lengths, radii, mounts and actuator zeros fitted to recorded samples",
    "batch": "many configurations at once: SIMD lanes and threads",
    "analysis": "model accuracy, order selection, box maximum",
    "io": "the arm as a description, and arm files (arm_file.hpp: JSON, link modalkin::arm_file)",
    "effort": "IK that uses the dynamics: of the joints that reach a target, those held with the least effort",
    "paper": "the paper's prototype, scenarios and its order 11 (namespace modalkin::paper)",
}
RANK = {folder: rank for rank, layer in enumerate(LAYERS) for folder in layer}
INCLUDE_LINE = re.compile(r'^\s*#\s*include\s+"modalkin/([^"]+)"', re.M)


def folder_of(relative: str) -> str:
    return relative.split("/")[0] if "/" in relative else "(umbrella)"


def scan():
    edges, problems = Counter(), []
    for header in sorted(INCLUDE.rglob("*.hpp")):
        relative = header.relative_to(INCLUDE).as_posix()
        source = folder_of(relative)
        text = header.read_text()
        lines = text.count("\n")
        if source != "generated" and lines > MAX_LINES:
            problems.append(f"{relative}: {lines} lines (at most {MAX_LINES} outside generated/)")
        if source != "(umbrella)" and source not in RANK:
            problems.append(f"{relative}: folder '{source}' is in no layer (scripts/include_graph.py LAYERS)")
            continue
        for target in INCLUDE_LINE.findall(text):
            destination = folder_of(target)
            if not (INCLUDE / target).exists():
                problems.append(f"{relative}: includes modalkin/{target}, which does not exist")
                continue
            if source == "(umbrella)" or destination == source:
                continue
            if destination == "(umbrella)" or RANK[destination] >= RANK[source]:
                problems.append(f"{relative} -> modalkin/{target}: {source} may not include {destination}")
            edges[(source, destination)] += 1
    return edges, problems


def render(edges) -> str:
    out = [
        "# The layers of `include/modalkin`",
        "",
        "Written by `scripts/include_graph.py` from the headers' `#include` lines (ctest `include_layers`",
        "checks that it is current and that no arrow points up). Each folder includes only its own",
        "headers and those of lower layers; folders of one layer do not include one another.",
        "",
        "```mermaid",
        "flowchart BT",
    ]
    for layer in LAYERS:
        for folder in layer:
            out.append(f'  {folder}["{folder}/"]')
    for (source, destination), count in sorted(edges.items()):
        out.append(f"  {source} -->|{count}| {destination}")
    out += ["```", "", "| layer | folder | what lives there |", "|---|---|---|"]
    for rank, layer in enumerate(LAYERS):
        for folder in layer:
            out.append(f"| {rank} | `{folder}/` | {ROLE[folder]} |")
    out += [
        "",
        "`modalkin/modalkin.hpp` includes every layer but three: the NLopt pose solver (`ik/pose.hpp`, link",
        "`modalkin::nlopt`), arm files (`io/`, link `modalkin::arm_file` for nlohmann-json's `arm_file.hpp`)",
        "and the paper's reproduction (`paper/`). Bodies of longer algorithms sit in a",
        "`detail/` folder beside their declarations.",
        "",
    ]
    return "\n".join(out)


def main() -> int:
    edges, problems = scan()
    text = render(edges)
    if "--check" in sys.argv:
        if not DOC.exists() or DOC.read_text() != text:
            problems.append("docs/architecture.md is stale: run python3 scripts/include_graph.py")
        for p in problems:
            print("include_graph:", p, file=sys.stderr)
        return 1 if problems else 0
    DOC.write_text(text)
    for p in problems:
        print("include_graph:", p, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
