#!/usr/bin/env python3
"""docs/api.md's examples are real answers, and stay so.

Every example in docs/api.md is a request line (every other ```json block
there must at least parse)

    **`METHOD /api/v1/PATH`** [, body `FILE`] [, admin] [, answers STATUS]

followed by a ```json block with the answer. This script builds a small
collection of generated models (ingested in a fixed order, so that its ids are
always the same), serves it, sends every example's request and:

  check (the default, a ctest): each block must parse, the status must be the
      one written, and the block must have exactly the keys of the real answer,
      at every depth (a list is compared by its first element);
  --write: rewrites every block with the real answer, arrays cut to their
      first two entries.

usage: api_examples.py TOPOMATCH_BINARY DOCS_API_MD [--write]
"""
import http.client
import json
import os
import re
import subprocess
import sys
import tempfile
import time

# The collection: file name, class, `topomatch generate` arguments.
MODELS = [
    ("creature-k4-s1-p0.off", "creature-k4-s1", "--limbs 4 --species 1 --pose 0"),
    ("creature-k4-s1-p1.off", "creature-k4-s1", "--limbs 4 --species 1 --pose 1"),
    ("creature-k4-s1-p2.off", "creature-k4-s1", "--limbs 4 --species 1 --pose 2"),
    ("creature-k6-s3-p0.off", "creature-k6-s3", "--limbs 6 --species 3 --pose 0"),
    ("creature-k6-s3-p1.off", "creature-k6-s3", "--limbs 6 --species 3 --pose 1"),
    ("torus-0.off", "torus", "--shape torus"),
    ("torus-1.off", "torus", "--shape torus --vertices 2400"),  # plain shapes have no seed: another tessellation
]
# Bodies the examples may send, made beside the collection.
BODIES = {
    "creature-k4-s1-p3.off": "--limbs 4 --species 1 --pose 3",
    "new-ellipsoid.off": "--shape ellipsoid",
}
TOKEN = "example-admin-token-0123456789"
REQUEST = re.compile(r"^\*\*`(GET|POST|DELETE) (/api/v1/\S+)`\*\*(.*)$")


def fail(message):
    print("api_examples: FAILED: " + message, file=sys.stderr)
    sys.exit(1)


def run(*args):
    result = subprocess.run(args, capture_output=True, text=True)
    if result.returncode != 0:
        fail(" ".join(args) + ":\n" + result.stderr)
    return result.stdout


def examples(text):
    """(line index of the request, method, target, body, admin, status, block start, block end, block text)"""
    lines = text.split("\n")
    found = []
    for i, line in enumerate(lines):
        m = REQUEST.match(line)
        if not m:
            continue
        rest = m.group(3)
        body = re.search(r"body `([^`]+)`", rest)
        status = re.search(r"answers (\d{3})", rest)
        j = i + 1
        while j < len(lines) and lines[j].strip() == "":
            j += 1
        if j >= len(lines) or lines[j].strip() != "```json":
            fail(f"docs/api.md line {i + 1}: the request is not followed by a ```json block")
        end = j + 1
        while end < len(lines) and lines[end].strip() != "```":
            end += 1
        found.append(dict(line=i, method=m.group(1), target=m.group(2), body=body.group(1) if body else None,
                          admin=", admin" in rest, status=int(status.group(1)) if status else 200,
                          start=j + 1, end=end, text="\n".join(lines[j + 1:end])))
    return lines, found


def shape(value):
    """The keys of a JSON value at every depth: dicts by key, lists by their first element."""
    if isinstance(value, dict):
        return {k: shape(v) for k, v in value.items()}
    if isinstance(value, list):
        return [shape(value[0])] if value else []
    return None


def differences(doc, real, path="$"):
    out = []
    if isinstance(real, dict) and isinstance(doc, dict):
        for k in sorted(set(real) - set(doc)):
            out.append(f"{path}.{k}: sent by the server, missing in the example")
        for k in sorted(set(doc) - set(real)):
            out.append(f"{path}.{k}: in the example, not sent by the server")
        for k in sorted(set(doc) & set(real)):
            out += differences(doc[k], real[k], f"{path}.{k}")
    elif isinstance(real, list) and isinstance(doc, list):
        if real and doc:
            out += differences(doc[0], real[0], path + "[0]")
    elif (real is None) != (doc is None):
        out.append(f"{path}: {'an object or list' if doc is not None else 'a value'} in the example, "
                   f"{'an object or list' if real is not None else 'a value'} from the server")
    return out


def cut(value):
    """The answer as written in the docs: arrays of more than four entries cut to their first two."""
    if isinstance(value, dict):
        return {k: cut(v) for k, v in value.items()}
    if isinstance(value, list):
        return [cut(v) for v in (value[:2] if len(value) > 4 else value)]
    if isinstance(value, float):
        return round(value, 4)
    return value


def dump(value, depth=0):
    """JSON with the first two levels of objects one key a line, deeper ones on one line."""
    if isinstance(value, dict) and value and depth < 2:
        pad = "  " * (depth + 1)
        items = [f"{pad}{json.dumps(k)}: {dump(v, depth + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + "  " * depth + "}"
    return json.dumps(value, separators=(", ", ": "))


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    binary, doc = sys.argv[1], sys.argv[2]
    write = "--write" in sys.argv[3:]
    text = open(doc, encoding="utf-8").read()
    lines, found = examples(text)
    # Every other JSON block in the page (a fragment of an answer) must parse too.
    checked = {ex["start"] for ex in found}
    for i, line in enumerate(lines):
        if line.strip() == "```json" and i + 1 not in checked:
            end = lines.index("```", i + 1)
            try:
                json.loads("\n".join(lines[i + 1:end]))
            except json.JSONDecodeError as e:
                fail(f"docs/api.md line {i + 2}: the JSON block does not parse ({e})")
    if len(found) < 8:
        fail(f"only {len(found)} examples found in {doc}")
    with tempfile.TemporaryDirectory() as work:
        models = os.path.join(work, "models")
        os.mkdir(models)
        for name, _, args in MODELS:
            sized = args if "--vertices" in args else args + " --vertices 2000"
            run(binary, "generate", *sized.split(), "-o", os.path.join(models, name))
        for name, args in BODIES.items():
            run(binary, "generate", *args.split(), "--vertices", "2000", "-o", os.path.join(work, name))
        with open(os.path.join(models, "labels.csv"), "w") as f:
            f.write("file,class\n" + "".join(f"{n},{c}\n" for n, c, _ in MODELS))
        db = os.path.join(work, "models.db")
        # One job: the models are committed, and numbered, in the order listed.
        run(binary, "ingest", "--quiet", "--jobs", "1", "--db", db, "--labels", os.path.join(models, "labels.csv"),
            *[os.path.join(models, n) for n, _, _ in MODELS])
        with open(os.path.join(work, "token"), "w") as f:
            f.write(TOKEN + "\n")
        log = os.path.join(work, "serve.log")
        with open(log, "wb") as out:
            server = subprocess.Popen([binary, "serve", "--db", db, "--port", "0", "--threads", "1",
                                       "--admin-token-file", os.path.join(work, "token")],
                                      stdout=out, stderr=subprocess.STDOUT)
        try:
            port = None
            for _ in range(600):
                found_port = re.search(r"listening on http://127\.0\.0\.1:(\d+)", open(log).read())
                if found_port:
                    port = int(found_port.group(1))
                    break
                if server.poll() is not None:
                    fail("serve exited:\n" + open(log).read())
                time.sleep(0.05)
            if port is None:
                fail("serve did not start")
            problems = []
            for ex in found:
                headers = {"Authorization": "Bearer " + TOKEN} if ex["admin"] else {}
                body = open(os.path.join(work, ex["body"]), "rb").read() if ex["body"] else None
                connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
                connection.request(ex["method"], ex["target"], body=body, headers=headers)
                reply = connection.getresponse()
                data = reply.read()
                connection.close()
                where = f"docs/api.md line {ex['line'] + 1} ({ex['method']} {ex['target']})"
                if reply.status != ex["status"]:
                    problems.append(f"{where}: answered {reply.status}, the example says {ex['status']}: {data[:300]!r}")
                    continue
                real = json.loads(data)
                if write:
                    ex["new"] = dump(cut(real))
                    continue
                try:
                    written = json.loads(ex["text"])
                except json.JSONDecodeError as e:
                    problems.append(f"{where}: the example is not JSON ({e})")
                    continue
                problems += [f"{where}: {d}" for d in differences(written, real)]
        finally:
            server.terminate()
            server.wait(timeout=30)
    if write:
        if problems:
            fail("\n  " + "\n  ".join(problems))
        for ex in reversed(found):
            lines[ex["start"]:ex["end"]] = ex["new"].split("\n")
        with open(doc, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
        print(f"api_examples: rewrote {len(found)} examples in {doc}")
        return 0
    if problems:
        fail("\n  " + "\n  ".join(problems))
    print(f"api_examples: {len(found)} examples match the server's answers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
