#!/usr/bin/env python3
"""The slow cases of the attack on `topomatch serve`, each a few seconds:

  attacks.py TOPOMATCH CASE

CASE is one of:
  fd-exhaustion   descriptors used up (RLIMIT_NOFILE 64, a connection limit
                  above it): the accept loop backs off instead of spinning, logs
                  a line per interval, counts the failures, and recovers
  connection-cap  the default limit derived from RLIMIT_NOFILE: no accept
                  failure at all, one log line, and a waiting client is
                  served once a connection closes
  big-upload      a 200k-vertex mesh sent to search costs a worker well under a
                  second (413 naming the limit), as does one just under the
                  query limit (answered, or 422 once the CPU budget is gone)
  fans            240,000 triangles on one edge and 120,000 at one vertex, sent
                  to /search, /describe and /mesh: each refused (422, naming
                  the fan) for well under a second of server CPU, whatever
                  the CPU budget
  full-disk       DELETE on a full disk succeeds (root only: a private mount
                  namespace with a small tmpfs; skipped otherwise)

Exit 0 on success, 1 with a message on failure, 77 when the case cannot run here.
"""
import atexit
import http.client
import json
import math
import os
import re
import resource
import shutil
import socket
import sqlite3
import subprocess
import sys
import tempfile
import time

SKIP = 77
CLK_TCK = os.sysconf("SC_CLK_TCK")
# Every server started, so that a failing case (sys.exit from fail) leaves none running.
STARTED = []


@atexit.register
def kill_servers():
    for process in STARTED:
        if process.poll() is None:
            process.kill()
            process.wait()


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print("ok: " + message)


class Server:
    """`topomatch serve` on a free port, its log in a file."""

    def __init__(self, binary, db, log, args=(), nofile=None):
        self.log = log
        limit = None if nofile is None else (lambda: resource.setrlimit(resource.RLIMIT_NOFILE, (nofile, nofile)))
        with open(log, "wb") as out:
            self.process = subprocess.Popen([binary, "serve", "--db", db, "--create", "--port", "0", *args], stdout=out,
                                            stderr=subprocess.STDOUT, preexec_fn=limit)
        STARTED.append(self.process)
        deadline = time.time() + 30
        while time.time() < deadline:
            found = re.search(r"listening on http://127\.0\.0\.1:(\d+)", self.text())
            if found:
                self.port = int(found.group(1))
                return
            if self.process.poll() is not None:
                fail("serve exited at start:\n" + self.text())
            time.sleep(0.02)
        self.process.kill()
        fail("serve did not start:\n" + self.text())

    def text(self):
        with open(self.log, "rb") as f:
            return f.read().decode("utf-8", "replace")

    def cpu_seconds(self):
        with open("/proc/%d/stat" % self.process.pid) as f:
            fields = f.read().rsplit(")", 1)[1].split()
        return (int(fields[11]) + int(fields[12])) / CLK_TCK  # utime, stime

    def request(self, method, target, body=None, headers=None, timeout=30):
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=timeout)
        connection.request(method, target, body=body, headers=headers or {})
        reply = connection.getresponse()
        data = reply.read()
        connection.close()
        return reply.status, data

    def metric(self, series):
        _, text = self.request("GET", "/api/v1/metrics")
        for line in text.decode().splitlines():
            if line.startswith(series + " "):
                return float(line.split()[-1])
        return None

    def stop(self):
        self.process.terminate()
        try:
            self.process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()


def idle_connections(port, count):
    sockets = []
    for _ in range(count):
        s = socket.create_connection(("127.0.0.1", port), timeout=5)
        sockets.append(s)
    return sockets


def torus_off(rings, segments):
    """A closed torus with rings x segments vertices, as OFF text."""
    lines = ["OFF", "%d %d 0" % (rings * segments, 2 * rings * segments)]
    for i in range(rings):
        u = 2 * math.pi * i / rings
        for j in range(segments):
            v = 2 * math.pi * j / segments
            r = 1.0 + 0.35 * math.cos(v)
            lines.append("%.6f %.6f %.6f" % (r * math.cos(u), r * math.sin(u), 0.35 * math.sin(v)))
    for i in range(rings):
        for j in range(segments):
            a = i * segments + j
            b = ((i + 1) % rings) * segments + j
            c = ((i + 1) % rings) * segments + (j + 1) % segments
            d = i * segments + (j + 1) % segments
            lines.append("3 %d %d %d" % (a, b, c))
            lines.append("3 %d %d %d" % (a, c, d))
    return ("\n".join(lines) + "\n").encode()


def random_soup(n):
    """OFF text of n random points and 2n triangles on random corners."""
    import random
    r = random.Random(1)
    lines = ["OFF", "%d %d 0" % (n, 2 * n)]
    lines += ["%.6f %.6f %.6f" % (r.random(), r.random(), r.random()) for _ in range(n)]
    lines += ["3 %d %d %d" % (r.randrange(n), r.randrange(n), r.randrange(n)) for _ in range(2 * n)]
    return ("\n".join(lines) + "\n").encode()


def case_fd_exhaustion(binary, scratch):
    server = Server(binary, os.path.join(scratch, "m.db"), os.path.join(scratch, "serve.log"),
                    ["--max-connections", "1000"], nofile=64)
    held = idle_connections(server.port, 100)
    time.sleep(0.5)  # the listener meets EMFILE now
    before = server.cpu_seconds()
    time.sleep(3.0)
    used = server.cpu_seconds() - before
    lines = [l for l in server.text().splitlines() if "accept" in l]
    print("server CPU over 3 s with descriptors used up: %.2f s; accept log lines: %d" % (used, len(lines)))
    check(used < 0.3, "the accept loop does not spin (%.2f s of CPU in 3 s)" % used)
    check(1 <= len(lines) <= 2, "accept failures logged once per interval, not per attempt (%d lines)" % len(lines))
    check("EMFILE" in lines[0], "the line names the errno: " + lines[0])
    for s in held:
        s.close()
    deadline = time.time() + 5
    status = None
    while time.time() < deadline and status != 200:
        try:
            status, _ = server.request("GET", "/api/v1/healthz", timeout=2)
        except OSError:
            time.sleep(0.05)
    check(status == 200, "serving again once the descriptors are free")
    failures = server.metric('topomatch_accept_failures_total{reason="EMFILE"}')
    check(failures is not None and failures >= 1, "/metrics counts the EMFILE failures (%s)" % failures)
    server.stop()


def case_connection_cap(binary, scratch):
    server = Server(binary, os.path.join(scratch, "m.db"), os.path.join(scratch, "serve.log"), nofile=64)
    found = re.search(r"at most (\d+) connections", server.text())
    check(found is not None and int(found.group(1)) == 32, "the limit is derived from RLIMIT_NOFILE 64: 32")
    held = idle_connections(server.port, 32)
    time.sleep(0.3)
    # At the limit, a new client is let in by closing the connection that
    # has waited longest for a request (2 s at least), instead of waiting
    # for a close.
    started = time.time()
    waiting = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    waiting.sendall(b"GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    answer = waiting.recv(4096)
    served_in = time.time() - started
    check(answer.startswith(b"HTTP/1.1 200"), "a client over the limit is served")
    check(served_in < 4.0, "within seconds, not after the 60 s idle timeout (%.2f s)" % served_in)
    held[0].settimeout(2)
    try:
        gone = held[0].recv(1) == b""
    except OSError:
        gone = True
    check(gone, "the connection idle the longest was closed to make room")
    more = idle_connections(server.port, 48)
    before = server.cpu_seconds()
    time.sleep(2.0)
    used = server.cpu_seconds() - before
    check(used < 0.3, "at the limit the server is idle (%.2f s of CPU in 2 s)" % used)
    check(server.metric("topomatch_connections_open") <= 32, "never more than the limit open")
    for s in held[1:] + more:
        s.close()
    time.sleep(0.3)
    # Clients whose requests are on their way are never taken for idle ones:
    # more at once than the limit, every one answered.
    clients = [socket.create_connection(("127.0.0.1", server.port), timeout=10) for _ in range(40)]
    for c in clients:
        c.sendall(b"GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    answered = 0
    for c in clients:
        try:
            answered += c.recv(4096).startswith(b"HTTP/1.1 200")
        except OSError:
            pass
        c.close()
    check(answered == 40, "40 requests at once over a limit of 32: all answered (%d)" % answered)
    # Nor is the one free slot's newcomer when every other slot is a slow
    # sender (reading, so never evicted): its request is read and answered.
    slow = idle_connections(server.port, 31)
    for c in slow:
        c.sendall(b"GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\n")
    time.sleep(0.3)
    newcomer = socket.create_connection(("127.0.0.1", server.port), timeout=5)
    time.sleep(0.2)  # as a client between its connect and its first bytes (a TLS proxy, a slow network)
    newcomer.sendall(b"GET /api/v1/healthz HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
    try:
        reply = newcomer.recv(4096)
    except OSError:
        reply = b""
    check(reply.startswith(b"HTTP/1.1 200"), "beside 31 slow senders a new client is answered (%r)" % reply[:40])
    for c in slow + [newcomer]:
        c.close()
    text = server.text()
    check("accept failed" not in text, "no accept ever failed")
    pauses = [l for l in text.splitlines() if "connection limit of 32 reached" in l]
    check(len(pauses) == 1, "the limit is logged once per interval (%d lines)" % len(pauses))
    reached = server.metric("topomatch_connection_limit_reached_total")
    check(reached is not None and reached >= 1, "/metrics counts the pauses (%s)" % reached)
    check(server.metric("topomatch_connections_max") == 32, "/metrics shows the limit")
    evicted = server.metric("topomatch_idle_connections_evicted_total")
    check(evicted is not None and evicted >= 1, "/metrics counts the idle connections closed (%s)" % evicted)
    server.stop()


def timed_search(server, mesh):
    """POST /search of `mesh`: status, body, wall seconds, server CPU seconds."""
    before = server.cpu_seconds()
    start = time.time()
    status, body = server.request("POST", "/api/v1/search", mesh, {"Content-Type": "model/off"})
    return status, body, time.time() - start, server.cpu_seconds() - before


def case_big_upload(binary, scratch):
    server = Server(binary, os.path.join(scratch, "m.db"), os.path.join(scratch, "serve.log"), ["--threads", "1"])
    status, body, wall, used = timed_search(server, torus_off(400, 400))  # 160,000 vertices
    print("160k-vertex search: %d in %.2f s wall, %.2f s server CPU" % (status, wall, used))
    # Simplified first, so answered; on a loaded machine the budget may still
    # run out, and the refusal must then say so.
    check(status in (200, 422), "answered from a simplified copy, or refused by the budget (%d: %s)" % (status, body[:200]))
    if status == 200:
        mesh = json.loads(body)["query"]["mesh"]
        check(mesh["vertices"] <= 20000, "extracted at query_simplify_vertices (%d vertices)" % mesh["vertices"])
        check(any("simplified from 160000" in w for w in mesh["warnings"]), "and it says so: %s" % mesh["warnings"])
    else:
        check(json.loads(body)["error"]["code"] == "budget_exceeded", "the refusal is budget_exceeded")
    check(used < 1.5, "a worker is held about a second at most (%.2f s of CPU)" % used)

    # faces that share no edge: nothing to simplify
    status, body, wall, used = timed_search(server, random_soup(100000))
    print("100k-vertex soup of separate faces: %d, %.2f s server CPU" % (status, used))
    check(status in (413, 422), "refused (%d: %s)" % (status, body[:160]))
    check(used < 1.5, "at a bounded cost (%.2f s of CPU)" % used)

    status, body, wall, used = timed_search(server, torus_off(240, 240))  # 57,600 vertices
    print("57.6k-vertex search: %d in %.2f s wall, %.2f s server CPU" % (status, wall, used))
    # One closed surface as sent: simplified and described as it is, never
    # wrapped because the simplification left a few non-manifold edges (it was
    # wrapped to 1,059 vertices in 1.25 s, past the budget).
    check(status == 200, "answered (%d %s)" % (status, body[:200]))
    if status == 200:
        surface = json.loads(body)["query"]["mesh"]["surface"]
        check(surface["described"] == "as read", "described as read, not wrapped (%s)" % surface)
    check(used < 1.5, "a worker is held about a second at most (%.2f s of CPU)" % used)
    server.stop()


def edge_fan_off(n):
    """n triangles sharing the edge (0, 1): no surface, and quadratic to orient or simplify."""
    lines = ["OFF", "%d %d 0" % (n + 2, n), "0 0 0", "1 0 0"]
    lines += ["0.5 %f %f" % ((k % 100) / 100.0, 1 + k / 1000.0) for k in range(n)]
    lines += ["3 0 1 %d" % (k + 2) for k in range(n)]
    return ("\n".join(lines) + "\n").encode()


def bow_tie_off(n):
    """n triangles meeting only at vertex 0: a fan at one vertex."""
    lines = ["OFF", "%d %d 0" % (2 * n + 1, n), "0 0 0"]
    for k in range(n):
        a = 2 * math.pi * k / n
        b = a + math.pi / n * 0.5
        lines.append("%f %f %f" % (math.cos(a), math.sin(a), (k % 7) * 0.01))
        lines.append("%f %f %f" % (math.cos(b), math.sin(b), (k % 5) * 0.01))
    lines += ["3 0 %d %d" % (2 * k + 1, 2 * k + 2) for k in range(n)]
    return ("\n".join(lines) + "\n").encode()


def case_fans(binary, scratch):
    # The budget is 10 s here: the fans must be refused by what they are, not
    # by running out of it (240k on one edge took 32 s of CPU before).
    server = Server(binary, os.path.join(scratch, "m.db"), os.path.join(scratch, "serve.log"),
                    ["--threads", "1", "--query-cpu-ms", "10000"])
    for name, mesh, says in [("240k triangles on one edge", edge_fan_off(240000), "share one edge"),
                             ("120k triangles at one vertex", bow_tie_off(120000), "meet at one vertex")]:
        for target in ("/api/v1/search", "/api/v1/describe", "/api/v1/mesh"):
            before = server.cpu_seconds()
            status, body = server.request("POST", target, mesh, {"Content-Type": "model/off"})
            used = server.cpu_seconds() - before
            print("%s to %s: %d, %.2f s server CPU" % (name, target, status, used))
            check(status == 422 and says in body.decode(errors="replace"),
                  "refused as a fan (%d %s)" % (status, body[:160]))
            check(used < 1.0, "for well under a second of CPU (%.2f s)" % used)
    server.stop()


def case_full_disk(binary, scratch):
    if os.geteuid() != 0 or shutil.which("unshare") is None:
        print("skipped: needs root and unshare for a private tmpfs mount")
        sys.exit(SKIP)
    if os.environ.get("TOPOMATCH_ATTACK_IN_NAMESPACE") != "1":
        env = dict(os.environ, TOPOMATCH_ATTACK_IN_NAMESPACE="1")
        result = subprocess.run(["unshare", "-m", "--propagation", "private", sys.executable, __file__, binary,
                                 "full-disk", scratch], env=env)
        sys.exit(result.returncode)
    disk = os.path.join(scratch, "disk")
    os.makedirs(disk, exist_ok=True)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=16m", "tmpfs", disk]).returncode != 0:
        print("skipped: cannot mount a tmpfs here")
        sys.exit(SKIP)
    try:
        db = os.path.join(disk, "m.db")
        meshes = os.path.join(scratch, "meshes")
        os.makedirs(meshes, exist_ok=True)
        for i, (rings, segments) in enumerate([(30, 20), (34, 22), (38, 24)]):
            with open(os.path.join(meshes, "t%d.off" % i), "wb") as f:
                f.write(torus_off(rings, segments))
        ingest = subprocess.run([binary, "ingest", "--quiet", "--db", db, meshes], capture_output=True)
        check(ingest.returncode == 0, "three models ingested")
        check(os.path.exists(db + "-reserve"), "the database has its reserve file")
        token = os.path.join(scratch, "token")
        with open(token, "w") as f:
            f.write("tok")
        server = Server(binary, db, os.path.join(scratch, "serve.log"), ["--admin-token-file", token])
        filler = os.open(os.path.join(disk, "filler"), os.O_WRONLY | os.O_CREAT, 0o600)
        for chunk in (1 << 20, 65536, 4096, 512):
            try:
                while True:
                    os.write(filler, b"\0" * chunk)
            except OSError:
                pass
        os.close(filler)
        stat = os.statvfs(disk)
        print("free on the disk: %d bytes" % (stat.f_bavail * stat.f_frsize))
        auth = {"Authorization": "Bearer tok"}
        status, body = server.request("POST", "/api/v1/admin/models?name=more", torus_off(44, 30), auth)
        check(status == 507 and json.loads(body)["error"]["code"] == "disk_full",
              "an ingest on the full disk is 507 disk_full (%d %s)" % (status, body[:120]))
        status, body = server.request("DELETE", "/api/v1/admin/models/1", headers=auth)
        check(status == 200, "DELETE works on the full disk (%d %s)" % (status, body[:200]))
        check(server.request("GET", "/api/v1/models/1")[0] == 404, "the model is gone")
        check(server.request("GET", "/api/v1/healthz")[0] == 200, "the server is healthy")
        check(not os.path.exists(db + "-reserve"), "the reserve was given back for it")
        # Without room to set the reserve aside again, ingests are refused, so
        # the room the first delete freed is there for the next.
        for i in range(3):
            status, body = server.request("POST", "/api/v1/admin/models?name=after%d" % i, torus_off(31 + 2 * i, 21), auth)
            check(status == 507 and json.loads(body)["error"]["code"] == "disk_full",
                  "an ingest while the reserve cannot be remade is 507 disk_full (%d %s)" % (status, body[:160]))
        status, body = server.request("DELETE", "/api/v1/admin/models/3", headers=auth)
        check(status == 200, "a second DELETE on the full disk works (%d %s)" % (status, body[:200]))
        os.remove(os.path.join(disk, "filler"))
        status, _ = server.request("DELETE", "/api/v1/admin/models/2", headers=auth)
        check(status == 200, "with room again, the next delete works")
        check(os.path.exists(db + "-reserve"), "and makes the reserve again")
        status, body = server.request("POST", "/api/v1/admin/models?name=room", torus_off(36, 20), auth)
        check(status == 201, "with the reserve back, ingests are accepted again (%d %s)" % (status, body[:160]))
        server.stop()
        connection = sqlite3.connect(db)
        check(connection.execute("PRAGMA integrity_check").fetchone()[0] == "ok", "the database is intact")
        check(connection.execute("SELECT COUNT(*) FROM models").fetchone()[0] == 1, "one model is left")
        connection.close()
    finally:
        subprocess.run(["umount", "-l", disk])


CASES = {
    "fd-exhaustion": case_fd_exhaustion,
    "connection-cap": case_connection_cap,
    "big-upload": case_big_upload,
    "fans": case_fans,
    "full-disk": case_full_disk,
}

if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[2] not in CASES:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    binary = sys.argv[1]
    if len(sys.argv) > 3:
        CASES[sys.argv[2]](binary, sys.argv[3])
    else:
        with tempfile.TemporaryDirectory(prefix="topomatch-attack-") as scratch:
            CASES[sys.argv[2]](binary, scratch)
