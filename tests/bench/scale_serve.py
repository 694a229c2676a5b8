#!/usr/bin/env python3
"""Start-up, memory and throughput of `topomatch serve` on a large database.

Starts the server on DB (a bench_scale collection, say), measures the time
until it listens and its resident memory, then runs CLIENTS keep-alive
clients searching by stored id (GET /api/v1/models/ID/similar?k=10, random
ids) for SECONDS and reports searches/s, latency p50/p99 and errors, and the
cost of a deep page of the model list. Prints one JSON object.

Usage: tests/bench/scale_serve.py BINARY DB [--clients 8] [--seconds 20]
"""
import argparse, http.client, json, os, random, re, subprocess, sys, threading, time


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100.0 * (len(values) - 1))))] if values else 0.0


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    return 0.0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("db")
    ap.add_argument("--clients", type=int, default=8)
    ap.add_argument("--seconds", type=float, default=20)
    args = ap.parse_args()

    started = time.monotonic()
    server = subprocess.Popen([args.binary, "serve", "--db", args.db, "--create", "--port", "0", "--threads", "2",
                               "--queue", "64"], stderr=subprocess.PIPE, text=True)
    port, log = None, []
    while port is None:
        line = server.stderr.readline()
        if not line:
            print("server exited:\n" + "".join(log), file=sys.stderr)
            return 1
        log.append(line)
        m = re.search(r"listening on http://[0-9.]+:(\d+) \((\d+) models", line)
        if m:
            port, models = int(m.group(1)), int(m.group(2))
    startup_s = time.monotonic() - started
    threading.Thread(target=lambda: [None for _ in server.stderr], daemon=True).start()
    out = {"db": args.db, "models": models, "startup_s": round(startup_s, 2), "rss_mb_after_start": round(rss_mb(server.pid))}

    def call(conn, path):
        conn.request("GET", path)
        r = conn.getresponse()
        body = r.read()
        return r.status, body

    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    ids = [m["id"] for m in json.loads(call(conn, "/api/v1/models?limit=1000")[1])["models"]]
    top = ids[-1] if ids else 1
    # Ids run from 1 to about the model count (bench_scale deletes nothing).
    t = time.monotonic()
    status, body = call(conn, f"/api/v1/models?limit=50&after={max(0, models - 100)}")
    out["deep_page_ms"] = round((time.monotonic() - t) * 1000, 2)
    t = time.monotonic()
    call(conn, "/api/v1/models?limit=50&offset=%d" % max(0, models - 100))
    out["deep_offset_page_ms"] = round((time.monotonic() - t) * 1000, 2)

    latencies, errors, done = [], [0], [0]
    lock = threading.Lock()
    stop_at = time.monotonic() + args.seconds

    def client(seed):
        rng = random.Random(seed)
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        mine = []
        while time.monotonic() < stop_at:
            mid = rng.randint(1, max(models, top))
            t0 = time.monotonic()
            try:
                status, _ = call(c, f"/api/v1/models/{mid}/similar?k=10")
            except Exception:
                status = 0
                c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
            mine.append((time.monotonic() - t0) * 1000)
            with lock:
                done[0] += 1
                if status != 200 and status != 404:
                    errors[0] += 1
        with lock:
            latencies.extend(mine)

    threads = [threading.Thread(target=client, args=(i,)) for i in range(args.clients)]
    t = time.monotonic()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    elapsed = time.monotonic() - t
    out.update({"clients": args.clients, "searches": done[0], "searches_per_s": round(done[0] / elapsed, 1),
                "p50_ms": round(percentile(latencies, 50), 2), "p99_ms": round(percentile(latencies, 99), 2),
                "errors": errors[0], "rss_mb_after_load": round(rss_mb(server.pid))})
    server.terminate()
    server.wait(timeout=120)
    print(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
