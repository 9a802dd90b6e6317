#!/usr/bin/env python3
"""Writes the seed corpora of the fuzz harnesses (scripts/fuzz.sh calls it).

usage: make_seeds.py REPO OUT

OUT/<harness>/ gets the example files and the bad inputs the reader tests feed the readers, read
from the tests themselves so that a new error test is a new seed without a copy to keep in step:
  model_yaml      examples/**/*.yaml that are models, and the inputs of tests/model/load_model_test.cpp
  scenario_yaml   examples/**/*.yaml that are scenarios and the cases of tests/sim/scenario_errors.yaml,
                  model paths rewritten relative to examples/cartpole/cases (the harness' base);
                  not the biped_hierarchical ones (slow, see below)
  matrix_market   the matrix inputs of tests/cli/matrix_market_test.cpp
  vector          the vector inputs of the same file
"""
import hashlib
import os
import re
import sys
from pathlib import Path

import yaml  # python3-yaml: only to read the scenario error table

LITERAL = r'"(?:[^"\\\n]|\\.)*"'
# One C++ string argument: adjacent literals ("a" "b"), or a raw literal R"(...)".
STRING = rf'(?:R"\((?P<raw>.*?)\)"|(?P<lits>{LITERAL}(?:\s*{LITERAL})*))'


def unescape(lits):
    parts = re.findall(LITERAL, lits)
    return "".join(bytes(p[1:-1], "utf-8").decode("unicode_escape") for p in parts)


def string_value(m):
    return m.group("raw") if m.group("raw") is not None else unescape(m.group("lits"))


def write(out_dir, texts):
    out_dir.mkdir(parents=True, exist_ok=True)
    for t in texts:
        data = t.encode("utf-8") if isinstance(t, str) else t
        (out_dir / hashlib.sha1(data).hexdigest()).write_bytes(data)
    return len(texts)


def model_test_inputs(src):
    """The texts EXPECT_MODEL_ERROR loads: literals, and edit(from, to) of kValid."""
    valid = re.search(r'const std::string kValid = R"\((.*?)\)";', src, re.S).group(1)
    texts = [valid]
    for m in re.finditer(rf'EXPECT_MODEL_ERROR\(\s*{STRING}\s*,', src, re.S):
        texts.append(string_value(m))
    edit = re.compile(rf'edit\(\s*{STRING}\s*,\s*', re.S)
    for m in edit.finditer(src):
        rest = re.match(STRING, src[m.end():], re.S)
        if rest:
            frm, to = string_value(m), string_value(rest)
            if frm in valid:
                texts.append(valid.replace(frm, to, 1))
    return texts


def mm_test_inputs(src):
    """(matrices, vectors) of the Matrix Market tests."""
    matrices = [string_value(m) for m in re.finditer(rf'(?:matrix\(|BadMatrix\{{)\s*{STRING}', src, re.S)]
    vectors = [string_value(m) for m in re.finditer(rf'(?:vector\(|check\()\s*{STRING}', src, re.S)]
    return matrices, vectors


def relative_models(text, scenario_dir, base):
    """The scenario's model paths rewritten from scenario_dir to base (the harness' base dir)."""
    def fix(m):
        target = (scenario_dir / m.group(2)).resolve()
        return m.group(1) + os.path.relpath(target, base)
    return re.sub(r'^((?:controller_)?model:\s*)([^\s#]+)', fix, text, flags=re.M)


def main():
    repo, out = Path(sys.argv[1]).resolve(), Path(sys.argv[2])
    examples = repo / "examples"
    base = examples / "cartpole" / "cases"
    models, scenarios = [], []
    for f in sorted(examples.rglob("*.yaml")):
        text = f.read_text()
        if re.search(r'^model:', text, re.M):
            # Loading a biped_hierarchical scenario plans the whole biped controller (about 3 s
            # under the sanitizers), which would leave the fuzzer a few executions a minute.
            if "biped_hierarchical" not in text:
                scenarios.append(relative_models(text, f.parent, base))
        else:
            models.append(text)
    models += model_test_inputs((repo / "tests/model/load_model_test.cpp").read_text())

    table = yaml.safe_load((repo / "tests/sim/scenario_errors.yaml").read_text())
    # The table's models are relative to examples/; ${EXAMPLES} is that directory.
    for c in table["cases"]:
        if "text" in c:
            t = c["text"]
        elif "append" in c:
            t = table["base"] + c["append"]
        else:
            t = table["base"].replace(c["replace"], c["with"], 1)
        t = relative_models(t.replace("${EXAMPLES}", str(examples)), examples, base)
        scenarios.append(t.replace(str(examples), os.path.relpath(examples, base)))

    matrices, vectors = mm_test_inputs((repo / "tests/cli/matrix_market_test.cpp").read_text())
    counts = {
        "model_yaml": write(out / "model_yaml", models),
        "scenario_yaml": write(out / "scenario_yaml", scenarios),
        "matrix_market": write(out / "matrix_market", matrices),
        "vector": write(out / "vector", vectors),
    }
    print(" ".join(f"{k}={v}" for k, v in counts.items()))


if __name__ == "__main__":
    main()
