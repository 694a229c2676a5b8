#!/usr/bin/env python3
"""Latency per endpoint under a mixed load, for each --mesh-workers setting.

Starts `topomatch serve --threads 2` on a database of BASE generated models,
then for SECONDS runs CLIENTS keep-alive clients, each drawing its requests at
random: searches by stored id (GET /models/ID/similar?k=10, half of them),
uploads of a 5k-vertex mesh (POST /search?k=10, a quarter) and listings (GET
/models?limit=20, a quarter). Prints the count, p50 and p99 of each endpoint,
once per --fast-workers value (1, the default, adds a thread for searches by
stored id; 0 leaves them behind uploads on the two workers, as before the
lanes existed), from one run.

Usage: tests/bench/mixed_load.py BINARY [--base 200] [--clients 16] [--seconds 30]
"""
import argparse, http.client, os, random, shutil, signal, statistics, subprocess, sys, tempfile, threading, time


def generate(binary, path, n, vertices):
    subprocess.run([binary, "generate", "--shape", "creature", "--limbs", str(2 + n % 6), "--species", str(n % 4),
                    "--pose", str(n), "--vertices", str(vertices), "-o", path], check=True, capture_output=True)
    return path


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100.0 * (len(values) - 1))))]


def wait_ready(port):
    for _ in range(400):
        try:
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
            c.request("GET", "/api/v1/healthz")
            if c.getresponse().status == 200:
                return
        except OSError:
            time.sleep(0.05)
    raise SystemExit("the server did not come up")


def run(binary, db, port, mesh_workers, uploads, ids, clients, seconds):
    server = subprocess.Popen([binary, "serve", "--db", db, "--port", str(port), "--threads", "2", "--queue", "256",
                               "--fast-workers", str(mesh_workers)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        wait_ready(port)
        latencies = {"similar": [], "search upload": [], "list": []}
        lock, stop = threading.Lock(), threading.Event()
        failures = []

        def client(seed):
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
            rng = random.Random(seed)
            while not stop.is_set():
                pick = rng.random()
                if pick < 0.5:
                    kind, method, path, body = "similar", "GET", f"/api/v1/models/{rng.choice(ids)}/similar?k=10", None
                elif pick < 0.75:
                    kind, method, path, body = "search upload", "POST", "/api/v1/search?k=10", rng.choice(uploads)
                else:
                    kind, method, path, body = "list", "GET", "/api/v1/models?limit=20", None
                t0 = time.perf_counter()
                c.request(method, path, body=body)
                r = c.getresponse()
                r.read()
                ms = (time.perf_counter() - t0) * 1000.0
                if r.status != 200:
                    failures.append((kind, r.status))
                    continue
                with lock:
                    latencies[kind].append(ms)

        threads = [threading.Thread(target=client, args=(i,)) for i in range(clients)]
        for t in threads:
            t.start()
        time.sleep(seconds)
        stop.set()
        for t in threads:
            t.join()
        print(f"--fast-workers {mesh_workers}: {clients} clients, {seconds:.0f} s"
              + (f", {len(failures)} non-200 answers" if failures else ""))
        for kind, lat in latencies.items():
            if lat:
                print(f"  {kind:14s} {len(lat):6d} requests  p50 {statistics.median(lat):8.2f} ms  "
                      f"p99 {percentile(lat, 99):8.2f} ms")
    finally:
        server.send_signal(signal.SIGTERM)
        server.wait(timeout=60)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--base", type=int, default=200)
    ap.add_argument("--clients", type=int, default=16)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--port", type=int, default=18433)
    args = ap.parse_args()
    scratch = tempfile.mkdtemp(prefix="topomatch-mixed-")
    try:
        base = [generate(args.binary, os.path.join(scratch, f"m{n}.off"), n, 2000) for n in range(args.base)]
        db = os.path.join(scratch, "models.db")
        subprocess.run([args.binary, "ingest", "--quiet", "--db", db] + base, check=True, capture_output=True)
        uploads = []
        for n in range(4):
            with open(generate(args.binary, os.path.join(scratch, f"q{n}.off"), 1000 + n, 5000), "rb") as f:
                uploads.append(f.read())
        ids = list(range(1, args.base + 1))
        for mesh_workers in (1, 0):
            run(args.binary, db, args.port, mesh_workers, uploads, ids, args.clients, args.seconds)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
