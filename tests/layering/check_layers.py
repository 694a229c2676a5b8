#!/usr/bin/env python3
"""The layering rule of docs/architecture.md, checked on every source file.

Every library lives in /usr/include, so a wrong include compiles; this check
is what makes it fail. It reads the #include lines of every C/C++ file under
core/, storage/, index/, api/, eval/, server/ and tests/ (and any other top
file or folder that is not web/, docs/, docker/, build*/ or hidden).

Rooms, by where a file lives:
  base, model, match   core/<room>/include/topomatch/<room>/, core/<room>/src/
  geometry  core/geometry/include/topomatch/{mesh,shapes,geodesic,spectral,descriptor}/,
            core/geometry/src/ and core/geometry/src/{those}/
  storage, index, api, eval   <room>/include/topomatch/<room>/, <room>/src/
  server    server/src/
  tests     tests/{core,storage,index,api,eval,server,bench,fuzz,support}/
A file anywhere else under those folders is reported, not skipped. A header
under an include/ folder is public; one under src/ is private.

Project headers (topomatch/<x>/..., the room by <x>) a room may include,
besides its own: model: base; match, geometry: base, model; storage: base,
model, match; index: + storage; api, eval: + geometry, index; server and
tests: everything, except tests/core/{base,model,match}/, which may include
only what their room may (tests_match links no geometry).
Every include whose room cannot be told by topomatch/<x>/ is resolved to a
file: a quoted one that exists next to the including file or starts with ..,
one that starts with a top folder and exists there, and a bare name that
only some room's own folder holds. It must land in the including file's
room (tests: in tests/); a public header may not include a private one by
path; a '..' after a named folder (topomatch/../storage/...) or in <> is
refused.

CGAL: of the public headers only CGAL_HEADERS below may include CGAL; every
other one is plain and may not reach CGAL through anything it includes. Only
geometry (and tests other than tests/core/{base,model,match}) may include
a CGAL_HEADERS header.

Third-party families, told by the header's name whether <> or "" is used:
  geometry: cgal, eigen, meshoptimizer in src/; a public header only cgal,
            and only if it is one of CGAL_HEADERS.
  base, model, match: none.   storage: sqlite, zstd in src/ only.
  index: hnswlib in src/ only.   api, eval: json.
  server: json; boost and spdlog in server/src/http/ and
          server/src/commands/serve.cpp only; cli11 in server/src/app/cli.cpp.
  tests: catch2, gbench, sqlite everywhere; see TEST_FAMILIES for the rest.
An #include that is neither <...> nor "..." (a macro) is refused.

Usage: check_layers.py REPO_ROOT. Prints each violation; exits 1 if any.
check_layers.py --self-test builds small trees that each break one rule on
top of a clean tree, checks that each is caught (in every broken file and
only there), and that the clean tree passes.
"""
import itertools
import os
import posixpath
import re
import sys
import tempfile
from collections import namedtuple

SOURCE_EXTENSIONS = (".h", ".hh", ".hpp", ".hxx", ".ipp", ".inl", ".tpp", ".c", ".cc", ".cpp", ".cxx")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
ANY_INCLUDE = re.compile(r"^\s*#\s*include\b")

# Folders at the top of the repository that hold rooms, and those that hold no C++ of ours.
TOP_FOLDERS = ("core", "storage", "index", "api", "eval", "server", "tests")
NOT_SOURCE_TOPS = ("web", "docs", "docker")

GEOMETRY_PARTS = ("mesh", "shapes", "geodesic", "spectral", "descriptor")
CORE_ROOMS = ("base", "model", "match", "geometry")
NAMED_ROOMS = ("base", "model", "match", "storage", "index", "api", "eval")  # topomatch/<room>/
TEST_FOLDERS = ("core", "storage", "index", "api", "eval", "server", "bench", "fuzz", "support")

# The folder of each room other than tests, holding its include/ and src/.
ROOM_FOLDERS = {room: f"core/{room}" for room in CORE_ROOMS}
ROOM_FOLDERS.update({room: room for room in ("storage", "index", "api", "eval", "server")})

# The public headers that include CGAL (every other public header is plain).
CGAL_HEADERS = {
    "topomatch/mesh/mesh.hpp",
    "topomatch/mesh/read_mesh.hpp",
    "topomatch/shapes/generate_shape.hpp",
}

# What each room may include from the project, besides itself.
EVERY_ROOM = {"base", "model", "match", "geometry", "storage", "index", "api", "eval", "server", "tests"}
ALLOWED_ROOMS = {
    "base": set(),
    "model": {"base"},
    "match": {"base", "model"},
    "geometry": {"base", "model"},
    "storage": {"base", "model", "match"},
    "index": {"base", "model", "match", "storage"},
    "api": {"base", "model", "match", "geometry", "storage", "index"},
    "eval": {"base", "model", "match", "geometry", "storage", "index"},
    "server": EVERY_ROOM,
    "tests": EVERY_ROOM,
}

# Third-party families: by the start of the path, or by the file's name.
FAMILY_PREFIXES = [
    ("CGAL/", "cgal"), ("Eigen/", "eigen"), ("unsupported/Eigen/", "eigen"), ("Spectra/", "eigen"),
    ("hnswlib/", "hnswlib"), ("nlohmann/", "json"), ("boost/", "boost"), ("spdlog/", "spdlog"),
    ("CLI/", "cli11"), ("catch2/", "catch2"), ("benchmark/", "gbench"),
]
FAMILY_NAMES = {
    "meshoptimizer.h": "meshoptimizer", "sqlite3.h": "sqlite", "sqlite3ext.h": "sqlite",
    "zstd.h": "zstd", "zdict.h": "zstd", "zstd_errors.h": "zstd", "hnswlib.h": "hnswlib",
}

# The families of the library rooms, in their private files and in their public headers
# (a public header of geometry may also use cgal if it is one of CGAL_HEADERS).
PRIVATE_FAMILIES = {"geometry": {"cgal", "eigen", "meshoptimizer"}, "storage": {"sqlite", "zstd"},
                    "index": {"hnswlib"}, "api": {"json"}, "eval": {"json"}}
PUBLIC_FAMILIES = {"api": {"json"}, "eval": {"json"}}

# Tests: what every test may include, and what else each tests/<folder>/ may.
TEST_FAMILIES_EVERYWHERE = {"catch2", "gbench", "sqlite"}  # tests open databases directly
TEST_FAMILIES = {
    "geometry": {"cgal"},            # tests/core/<geometry part>/: inspect the meshes they test
    "index": {"hnswlib"},            # the prefilter's graph
    "api": {"json", "boost"},
    "server": {"json", "boost"},
    "support": {"json", "boost"},
    "eval": {"json"},                # the report is JSON
    "bench": {"json"},               # bench_scale writes its figures as JSON
    "fuzz": {"cgal", "json"},        # fuzz_read_mesh checks the mesh; fuzz_request parses the answer
}

# Where a file lives: its room, whether it is a public header, and (if so) its include name.
Place = namedtuple("Place", "room public name")


# ---------------------------------------------------------------- where things live

def room_of_folder(x):
    """The room of the project headers under topomatch/<x>/, or None."""
    if x in NAMED_ROOMS:
        return x
    return "geometry" if x in GEOMETRY_PARTS else None


def room_of_header(header):
    """The room of a topomatch/... include, or None if no room has that folder."""
    parts = header.split("/")
    return room_of_folder(parts[1]) if len(parts) > 2 else None


def place_in_room(room, rest):
    """The Place of <room's folder>/<rest...>, or None."""
    if len(rest) > 3 and rest[:2] == ["include", "topomatch"] and room_of_folder(rest[2]) == room:
        return Place(room, True, "/".join(rest[1:]))
    if len(rest) > 1 and rest[0] == "src":
        if room != "geometry" or len(rest) == 2 or rest[1] in GEOMETRY_PARTS:
            return Place(room, False, None)
    return None


def place_of(rel):
    """The Place of a repository path, or None if it is in no room."""
    parts = rel.split("/")
    if parts[0] == "tests":
        return Place("tests", False, None) if len(parts) > 2 and parts[1] in TEST_FOLDERS else None
    for room, folder in ROOM_FOLDERS.items():
        if rel.startswith(folder + "/"):
            return place_in_room(room, rel[len(folder) + 1:].split("/"))
    return None


def room_at(rel):
    """The room of a repository path, or 'no room'."""
    place = place_of(rel)
    return place.room if place else "no room"


def tested_core_room(rel):
    """For tests/core/<x>/...: the core room <x> tests (tests/core/geometry/... too)."""
    parts = rel.split("/")
    if len(parts) > 3 and parts[1] == "core":
        room = "geometry" if parts[2] in GEOMETRY_PARTS else parts[2]
        return room if room in CORE_ROOMS else None
    return None


# ---------------------------------------------------------------- what a room may include

def family(header):
    """The third-party family of a header, by its name, or None."""
    path = re.sub(r"^(\./|\.\./)+", "", header)
    for prefix, fam in FAMILY_PREFIXES:
        if path.startswith(prefix):
            return fam
    return FAMILY_NAMES.get(posixpath.basename(path))


def allowed_families(rel, place):
    if place.room == "server":
        return server_families(rel)
    if place.room == "tests":
        return test_families(rel)
    if place.name in CGAL_HEADERS:
        return {"cgal"}
    return (PUBLIC_FAMILIES if place.public else PRIVATE_FAMILIES).get(place.room, set())


def server_families(rel):
    fams = {"json"}
    if rel.startswith("server/src/http/") or rel == "server/src/commands/serve.cpp":
        fams |= {"boost", "spdlog"}
    if rel == "server/src/app/cli.cpp":
        fams.add("cli11")
    return fams


def test_families(rel):
    folder = rel.split("/")[1]
    if folder == "core":
        folder = tested_core_room(rel)
    return TEST_FAMILIES_EVERYWHERE | TEST_FAMILIES.get(folder, set())


def allowed_rooms(rel, place):
    """The project rooms a file may include (its own included)."""
    tested = tested_core_room(rel) if place.room == "tests" else None
    if tested in ("base", "model", "match"):
        return ALLOWED_ROOMS[tested] | {tested, "tests"}
    return ALLOWED_ROOMS[place.room] | {place.room}


def where(rel, place):
    if place.public:
        return f"a public header of {place.room}"
    return f"{place.room} ({rel})"


# ---------------------------------------------------------------- reading the tree

def source_files(root):
    """Every C/C++ file of the repository that the check reads, as repository paths."""
    found = []
    for top in sorted(os.listdir(root)):
        if top.startswith(".") or top.startswith("build") or top in NOT_SOURCE_TOPS:
            continue
        for dirpath, dirnames, names in os.walk(os.path.join(root, top)):
            dirnames[:] = sorted(d for d in dirnames if d != "node_modules" and not d.startswith("."))
            found += [posixpath.join(os.path.relpath(dirpath, root).replace(os.sep, "/"), name)
                      for name in sorted(names) if name.endswith(SOURCE_EXTENSIONS)]
        if top.endswith(SOURCE_EXTENSIONS) and os.path.isfile(os.path.join(root, top)):
            found.append(top)
    return found


def read_includes(path):
    """[(line number, '<' or '"' or None, header)] of a file; None for an include no regex reads."""
    includes = []
    with open(path, encoding="utf-8", errors="replace") as f:
        for number, line in enumerate(f, 1):
            m = INCLUDE.match(line)
            if m:
                includes.append((number, m.group(1), m.group(2).strip()))
            elif ANY_INCLUDE.match(line):
                includes.append((number, None, line.strip()))
    return includes


def resolve(root, rel, kind, header, by_name):
    """What an include names:
    ("macro", None)        an include no regex reads
    ("family", f)          a third-party header of family f
    ("dots", None)         a '..' that climbs out of an include folder (or is in <>)
    ("file", path)         a repository path (relative, or rooted at a top folder)
    ("project", header)    a topomatch/... header
    ("bare", [paths])      a bare name that only these repository files end with
    ("system", None)       anything else: the standard library or the system
    """
    if kind is None:
        return "macro", None
    if family(header):
        return "family", family(header)
    parts = [p for p in header.split("/") if p not in ("", ".")]
    here = posixpath.dirname(rel)
    if ".." in parts and (kind == "<" or ".." in itertools.dropwhile("..".__eq__, parts)):
        return "dots", None
    if ".." in parts or (kind == '"' and os.path.isfile(os.path.join(root, here, *parts))):
        return "file", posixpath.normpath(posixpath.join(here, *parts))
    if parts and parts[0] in TOP_FOLDERS and os.path.isfile(os.path.join(root, *parts)):
        return "file", "/".join(parts)
    if parts and parts[0] == "topomatch":
        return "project", "/".join(parts)
    suffix = "/" + "/".join(parts)
    candidates = [c for c in by_name.get(parts[-1] if parts else "", []) if ("/" + c).endswith(suffix)]
    return ("bare", candidates) if candidates else ("system", None)


# ---------------------------------------------------------------- the rules

def family_problem(rel, place, fam):
    """A third-party include."""
    if fam in allowed_families(rel, place):
        return None
    if place.room == "geometry" and place.public:
        return f"{fam} in a public header of geometry (CGAL only in CGAL_HEADERS; Eigen, meshoptimizer only in src/)"
    return f"{fam} is not for {where(rel, place)}"


def file_problem(place, target):
    """An include that names a repository file by path."""
    if target == ".." or target.startswith("../"):
        return f"lands outside the repository ({target})"
    landed = place_of(target)
    if landed is None:
        return f"lands in {target}, which is in no room"
    if landed.room != place.room:
        return f"reaches into {landed.room}'s folder by path ({target}); include its topomatch/ headers"
    if place.public and not landed.public:
        return f"a public header includes a private one ({target})"
    return None


def project_problem(rel, place, header):
    """A topomatch/... include."""
    room = room_of_header(header)
    if room is None:
        return f"no room holds {header.rsplit('/', 1)[0]}/"
    if room not in allowed_rooms(rel, place):
        return f"{where(rel, place)} may not use {room}"
    if header in CGAL_HEADERS:
        if place.room not in ("geometry", "tests"):
            return f"pulls in CGAL: only geometry may include {header}"
        if place.public and place.name not in CGAL_HEADERS:
            return f"a plain header includes {header}, which pulls in CGAL"
    return None


def bare_problem(place, candidates):
    """A bare name (found through some include folder): it must be the room's own."""
    rooms = [room_at(c) for c in candidates]
    if place.room in rooms:
        return None
    return f"names {candidates[0]} of {rooms[0]} by a bare name; include its topomatch/ header"


def include_problem(rel, place, header, resolved):
    """What is wrong with one include of rel, or None."""
    what, target = resolved
    if what == "macro":
        return "an include the check cannot read (a macro?)"
    if what == "dots":
        return "a '..' that climbs out of an include folder"
    if what == "family":
        return family_problem(rel, place, target)
    if what == "file":
        return file_problem(place, target)
    if what == "project":
        return project_problem(rel, place, header)
    if what == "bare":
        return bare_problem(place, target)
    return None


def edges(resolved, public):
    """The repository files an include leads to, for the walk towards CGAL."""
    what, target = resolved
    if what == "file":
        return [target]
    if what == "project":
        return [public[target]] if target in public else []
    return target if what == "bare" else []


def includes_cgal_directly(resolved_includes):
    return any(r == ("family", "cgal") or (r[0] == "project" and r[1] in CGAL_HEADERS)
               for r in resolved_includes)


def cgal_reachers(resolved, public):
    """The plain public headers that reach CGAL only through another file: {path: via}.
    resolved: {path: [resolved include]} of every file read; public: {include name: path}."""
    reach = {rel for rel, includes in resolved.items() if includes_cgal_directly(includes)}
    grown = True
    while grown:  # add the files that include one that reaches CGAL, until none is left
        more = {rel for rel, includes in resolved.items() if rel not in reach
                and any(t in reach for r in includes for t in edges(r, public))}
        reach |= more
        grown = bool(more)
    result = {}
    for name, rel in public.items():
        if rel in reach and name not in CGAL_HEADERS and not includes_cgal_directly(resolved[rel]):
            result[rel] = next(t for r in resolved[rel] for t in edges(r, public) if t in reach)
    return result


def file_problems(root, rel, place, by_name):
    """([resolved include], [problem lines]) of one file of a room."""
    includes = read_includes(os.path.join(root, rel))
    resolved = [resolve(root, rel, kind, header, by_name) for _, kind, header in includes]
    problems = []
    for (number, kind, header), r in zip(includes, resolved):
        problem = include_problem(rel, place, header, r)
        if problem:
            shown = f"#include {kind}{header}{'>' if kind == '<' else kind}" if kind else header
            problems.append(f"{rel}:{number}: {shown}: {problem}")
    return resolved, problems


def find_problems(root):
    """(number of files read, [problem lines])."""
    paths = source_files(root)
    by_name = {}
    for rel in paths:
        by_name.setdefault(posixpath.basename(rel), []).append(rel)
    problems, resolved, public = [], {}, {}
    for rel in paths:
        place = place_of(rel)
        if place is None:
            problems.append(f"{rel}: in no known room (see the layout in check_layers.py)")
            continue
        try:
            resolved[rel], found = file_problems(root, rel, place, by_name)
        except FileNotFoundError:
            continue  # moved away while the check ran
        problems += found
        if place.public:
            public[place.name] = rel
    for rel, via in sorted(cgal_reachers(resolved, public).items()):
        problems.append(f"{rel}: a plain header, but it reaches CGAL through {via}")
    return len(paths), problems


def check(root):
    count, problems = find_problems(root)
    if count == 0:
        print(f"no sources under {root}")
        return 1
    for p in problems:
        print(p)
    print(f"{count} files checked, {len(problems)} layering problems")
    return 1 if problems else 0


# ---------------------------------------------------------------- the self-test

# A small tree that follows every rule; each case below adds or replaces files to break one rule.
CLEAN_TREE = {
    "core/base/include/topomatch/base/error.hpp": "#include <string>\n",
    "core/base/src/error.cpp": '#include "topomatch/base/error.hpp"\n#include <vector>\n',
    "core/model/include/topomatch/model/descriptor.hpp": '#include "topomatch/base/error.hpp"\n',
    "core/match/include/topomatch/match/rank.hpp": '#include "topomatch/model/descriptor.hpp"\n',
    "core/match/src/rank.cpp": '#include "topomatch/match/rank.hpp"\n#include "similarity_bound.hpp"\n',
    "core/match/src/similarity_bound.hpp": '#include "topomatch/model/descriptor.hpp"\n',
    "core/geometry/include/topomatch/mesh/mesh.hpp": "#include <CGAL/Surface_mesh.h>\n",
    "core/geometry/include/topomatch/mesh/mesh_fwd.hpp": "#include <cstddef>\n",
    "core/geometry/include/topomatch/mesh/check_mesh.hpp": '#include "topomatch/mesh/mesh_fwd.hpp"\n',
    "core/geometry/include/topomatch/shapes/generate_shape.hpp": '#include "topomatch/mesh/mesh.hpp"\n',
    "core/geometry/include/topomatch/descriptor/analyze.hpp":
        '#include "topomatch/model/descriptor.hpp"\n#include "topomatch/mesh/mesh_fwd.hpp"\n',
    "core/geometry/src/cgal_pch.hpp": "#include <CGAL/Surface_mesh.h>\n",
    "core/geometry/src/mesh/simplified_triangles.hpp": "#include <vector>\n",
    "core/geometry/src/mesh/simplified_triangles.cpp": '#include "simplified_triangles.hpp"\n#include <meshoptimizer.h>\n',
    "core/geometry/src/spectral/laplace.cpp":
        '#include "../mesh/simplified_triangles.hpp"\n#include <Eigen/SparseCore>\n#include <Spectra/SymEigsShiftSolver.h>\n',
    "core/geometry/src/descriptor/analyze.cpp":
        '#include "topomatch/descriptor/analyze.hpp"\n#include "topomatch/mesh/mesh.hpp"\n#include "simplified_triangles.hpp"\n',
    "core/geometry/src/geodesic/diameter.cpp": '#include "topomatch/mesh/mesh.hpp"\n#include <CGAL/boost/graph/helpers.h>\n',
    "storage/include/topomatch/storage/store.hpp": '#include "topomatch/model/descriptor.hpp"\n#include "topomatch/match/rank.hpp"\n',
    "storage/src/sqlite_handle.hpp": "#include <sqlite3.h>\n",
    "storage/src/store.cpp": '#include "topomatch/storage/store.hpp"\n#include "sqlite_handle.hpp"\n#include <zstd.h>\n',
    "index/include/topomatch/index/index.hpp": '#include "topomatch/storage/store.hpp"\n',
    "index/src/prefilter.cpp": '#include "topomatch/index/index.hpp"\n#include <hnswlib/hnswlib.h>\n',
    "api/include/topomatch/api/service.hpp": '#include "topomatch/index/index.hpp"\n#include <nlohmann/json_fwd.hpp>\n',
    "api/src/service.cpp": ('#include "topomatch/api/service.hpp"\n#include "topomatch/descriptor/analyze.hpp"\n'
                            '#include "service_json.hpp"\n#include <nlohmann/json.hpp>\n'),
    "api/src/service_json.hpp": "#include <nlohmann/json.hpp>\n",
    "eval/src/report.cpp": '#include "topomatch/storage/store.hpp"\n#include "topomatch/mesh/check_mesh.hpp"\n#include <nlohmann/json.hpp>\n',
    "server/src/app/cli.cpp": '#include "app/refuse.hpp"\n#include <CLI/CLI.hpp>\n',
    "server/src/app/refuse.hpp": '#include "topomatch/base/error.hpp"\n',
    "server/src/commands/serve.cpp":
        '#include "http/http_server.hpp"\n#include <boost/asio/io_context.hpp>\n#include <spdlog/spdlog.h>\n',
    "server/src/commands/ingest.cpp": '#include "topomatch/api/service.hpp"\n#include "topomatch/eval/report.hpp"\n#include <nlohmann/json.hpp>\n',
    "server/src/http/http_server.hpp": "#include <boost/beast/http.hpp>\n#include <poll.h>\n",
    "tests/core/test_meshes.hpp": '#include "topomatch/mesh/mesh.hpp"\n',
    "tests/core/mesh/read_mesh_test.cpp":
        '#include "test_meshes.hpp"\n#include "../../support/test_support.hpp"\n#include <CGAL/boost/graph/helpers.h>\n#include <catch2/catch.hpp>\n',
    "tests/core/match/rank_test.cpp": '#include "topomatch/match/rank.hpp"\n#include "test_support.hpp"\n#include <catch2/catch.hpp>\n',
    "tests/storage/store_test.cpp": '#include "topomatch/storage/store.hpp"\n#include "topomatch/shapes/generate_shape.hpp"\n#include <sqlite3.h>\n',
    "tests/index/prefilter_test.cpp": '#include "topomatch/index/index.hpp"\n#include <hnswlib/hnswlib.h>\n',
    "tests/api/service_test.cpp": '#include "topomatch/api/service.hpp"\n#include <nlohmann/json.hpp>\n#include <sqlite3.h>\n',
    "tests/server/serve_test.cpp": '#include "../support/http_client.hpp"\n#include <boost/asio/io_context.hpp>\n#include <nlohmann/json.hpp>\n',
    "tests/support/http_client.hpp": "#include <boost/beast/http.hpp>\n",
    "tests/support/test_support.hpp": "#include <string>\n",
    "tests/bench/bench_scale.cpp": '#include "topomatch/index/index.hpp"\n#include <benchmark/benchmark.h>\n#include <nlohmann/json.hpp>\n',
    "tests/fuzz/fuzz_read_mesh.cpp": '#include "topomatch/mesh/read_mesh.hpp"\n#include <CGAL/boost/graph/helpers.h>\n',
    "web/node_modules/x/addon.h": "#include <sqlite3.h>\n",   # not ours: not read
    "build/generated/web_assets.cpp": "#include <sqlite3.h>\n",
    "tests/layering/check_layers.py": "# not C++\n",
}

# name -> files that break one rule (added to, or replacing files of, CLEAN_TREE).
FAILING_CASES = {
    # 0. the rules of the first check
    "core uses sqlite": {"core/geometry/src/mesh/a.cpp": "#include <sqlite3.h>\n"},
    "core uses storage": {"core/geometry/src/descriptor/a.cpp": '#include "topomatch/storage/store.hpp"\n'},
    "match uses CGAL": {"core/match/src/a.cpp": "#include <CGAL/Surface_mesh.h>\n"},
    "storage uses api": {"storage/src/a.cpp": '#include "topomatch/api/service.hpp"\n'},
    "storage uses json": {"storage/src/a.cpp": "#include <nlohmann/json.hpp>\n"},
    "api uses beast": {"api/src/a.cpp": "#include <boost/beast/http.hpp>\n"},
    "a command uses CLI11": {"server/src/commands/a.cpp": "#include <CLI/CLI.hpp>\n"},
    "plain header reaches CGAL": {
        "core/geometry/include/topomatch/descriptor/p.hpp": '#include "topomatch/geodesic/q.hpp"\n',
        "core/geometry/include/topomatch/geodesic/q.hpp": "#include <CGAL/Simple_cartesian.h>\n"},
    "plain header includes a CGAL header": {
        "core/geometry/include/topomatch/mesh/p.hpp": '#include "topomatch/mesh/mesh.hpp"\n'},
    "storage uses sqlite in a public header": {"storage/include/topomatch/storage/p.hpp": "#include <sqlite3.h>\n"},
    "storage uses hnswlib": {"storage/src/a.cpp": "#include <hnswlib/hnswlib.h>\n"},
    "index uses hnswlib in a public header": {"index/include/topomatch/index/p.hpp": "#include <hnswlib/hnswlib.h>\n"},
    "serve's spdlog in another command": {"server/src/commands/a.cpp": "#include <spdlog/spdlog.h>\n"},
    # 1. quoted third-party includes
    "core quotes sqlite3.h": {"core/base/src/a.cpp": '#include "sqlite3.h"\n'},
    "storage quotes nlohmann/json.hpp": {"storage/src/a.cpp": '#include "nlohmann/json.hpp"\n'},
    # 2. relative includes across rooms
    "api reaches storage/src by ..": {"api/src/a.cpp": '#include "../../storage/src/sqlite_handle.hpp"\n'},
    "tests reach storage/src by ..": {"tests/api/a_test.cpp": '#include "../../storage/src/sqlite_handle.hpp"\n'},
    "a .. path to a missing file in another room": {"api/src/a.cpp": '#include "../../index/src/gone.hpp"\n'},
    "a .. path out of the repository": {"api/src/a.cpp": '#include "../../../elsewhere/x.hpp"\n'},
    "server reaches match's private header by ..": {"server/src/a.cpp": '#include "../../core/match/src/similarity_bound.hpp"\n'},
    "api names storage's private header bare": {"api/src/a.cpp": '#include "sqlite_handle.hpp"\n'},
    "api includes storage by repository path": {"api/src/a.cpp": '#include "storage/src/sqlite_handle.hpp"\n'},
    "public header includes its own private header": {
        "core/geometry/include/topomatch/mesh/p.hpp": '#include "../../../src/mesh/simplified_triangles.hpp"\n'},
    "a .. in an <> include": {"api/src/a.cpp": "#include <../storage/src/sqlite_handle.hpp>\n"},
    # 3. meshoptimizer outside geometry
    "api uses meshoptimizer": {"api/src/a.cpp": "#include <meshoptimizer.h>\n"},
    # 4. Eigen (or meshoptimizer, or unlisted CGAL) in a public header
    "Eigen in a public header": {"core/geometry/include/topomatch/spectral/p.hpp": "#include <Eigen/Dense>\n"},
    "meshoptimizer in a public header": {"core/geometry/include/topomatch/mesh/p.hpp": "#include <meshoptimizer.h>\n"},
    "CGAL in an unlisted public header": {"core/geometry/include/topomatch/mesh/p.hpp": "#include <CGAL/Surface_mesh.h>\n"},
    # 5. the CGAL headers outside geometry, the server included
    "server includes mesh.hpp": {"server/src/commands/a.cpp": '#include "topomatch/mesh/mesh.hpp"\n'},
    "api includes read_mesh.hpp": {"api/src/a.cpp": '#include "topomatch/mesh/read_mesh.hpp"\n'},
    "eval includes generate_shape.hpp": {"eval/include/topomatch/eval/p.hpp": '#include "topomatch/shapes/generate_shape.hpp"\n'},
    # 6. tests are checked
    "a test climbs out of topomatch/": {"tests/storage/a_test.cpp": '#include "topomatch/../storage/src/x.hpp"\n'},
    "a test reaches geometry's src by ..": {"tests/core/mesh/a_test.cpp": '#include "../../../core/geometry/src/mesh/simplified_triangles.hpp"\n'},
    "a test names geometry's private header bare": {"tests/core/mesh/a_test.cpp": '#include "simplified_triangles.hpp"\n'},
    "hnswlib in a test outside tests/index": {"tests/storage/a_test.cpp": "#include <hnswlib/hnswlib.h>\n"},
    "CGAL in a test of match": {"tests/core/match/a_test.cpp": "#include <CGAL/Surface_mesh.h>\n"},
    "a test of match includes geometry": {"tests/core/match/a_test.cpp": '#include "topomatch/mesh/mesh.hpp"\n'},
    "json in a geometry test": {"tests/core/mesh/a_test.cpp": "#include <nlohmann/json.hpp>\n"},
    "boost in a storage test": {"tests/storage/a_test.cpp": "#include <boost/asio/io_context.hpp>\n"},
    "spdlog in a server test": {"tests/server/a_test.cpp": "#include <spdlog/spdlog.h>\n"},
    # 7. storage, index and match know no geometry; model knows only base
    "storage includes mesh/": {"storage/src/a.cpp": '#include "topomatch/mesh/mesh_fwd.hpp"\n'},
    "storage includes descriptor/": {"storage/include/topomatch/storage/p.hpp": '#include "topomatch/descriptor/analyze.hpp"\n'},
    "match includes descriptor/": {"core/match/include/topomatch/match/p.hpp": '#include "topomatch/descriptor/analyze.hpp"\n'},
    "index includes geometry": {"index/src/a.cpp": '#include "topomatch/mesh/check_mesh.hpp"\n'},
    "model includes match": {"core/model/include/topomatch/model/p.hpp": '#include "topomatch/match/rank.hpp"\n'},
    "storage includes index": {"storage/src/a.cpp": '#include "topomatch/index/index.hpp"\n'},
    # 8. files and headers outside every known room
    "an unknown folder under index/": {"index/tools/a.cpp": "#include <vector>\n"},
    "an unknown folder under core/": {"core/plugins/src/a.cpp": "#include <vector>\n"},
    "the old core layout is no place": {"core/include/topomatch/base/p.hpp": "#include <vector>\n",
                                        "core/src/base/a.cpp": '#include "topomatch/base/p.hpp"\n',
                                        "core/src/cgal_pch.hpp": "#include <CGAL/Simple_cartesian.h>\n"},
    "an unknown geometry src folder": {"core/geometry/src/plugins/a.cpp": "#include <vector>\n"},
    "a header in the wrong room's include/": {"core/base/include/topomatch/mesh/p.hpp": "#include <vector>\n"},
    "a file loose in core/": {"core/a.cpp": "#include <vector>\n"},
    "a new top folder": {"plugins/a.cpp": "#include <vector>\n"},
    "an unknown tests folder": {"tests/scratch/a_test.cpp": "#include <vector>\n"},
    "server/include is not a place": {"server/include/p.hpp": "#include <vector>\n"},
    "an unknown topomatch/ folder": {"api/src/a.cpp": '#include "topomatch/plugins/p.hpp"\n'},
    "a computed include": {"api/src/a.cpp": "#include TOPOMATCH_HEADER\n"},
}


def problems_of_tree(tree):
    with tempfile.TemporaryDirectory() as root:
        for rel, text in tree.items():
            path = os.path.join(root, *rel.split("/"))
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(text)
        return find_problems(root)[1]


def self_test():
    wrong = 0
    problems = problems_of_tree(CLEAN_TREE)
    if problems:
        print("self-test 'clean': expected no problems, got:\n  " + "\n  ".join(problems))
        wrong += 1
    for name, broken in FAILING_CASES.items():
        problems = problems_of_tree({**CLEAN_TREE, **broken})
        missed = [rel for rel in broken if not any(p.startswith(rel + ":") for p in problems)]
        elsewhere = [p for p in problems if not p.startswith(tuple(rel + ":" for rel in broken))]
        if missed or elsewhere:
            print(f"self-test '{name}': expected problems in each of {sorted(broken)} only, got {problems or 'none'}")
            wrong += 1
    print(f"{1 + len(FAILING_CASES)} self-test trees, {wrong} wrong")
    return 1 if wrong else 0


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    return check(sys.argv[1] if len(sys.argv) > 1 else ".")


if __name__ == "__main__":
    sys.exit(main())
