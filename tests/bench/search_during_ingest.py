#!/usr/bin/env python3
"""Search latency by stored id while the same server ingests models.

Starts `topomatch serve` on a fresh database holding BASE generated models,
then measures GET /api/v1/models/ID/similar (k=10, with and without
explain=1) from one keep-alive client: first with the server otherwise idle,
then while a second client ingests INGEST more generated models through the
admin endpoint. Prints p50/p99 of each phase.

Usage: tests/bench/search_during_ingest.py BINARY [--base 100] [--ingest 200]
"""
import argparse, http.client, os, random, shutil, signal, statistics, subprocess, sys, tempfile, threading, time


def generate(binary, folder, count, offset):
    paths = []
    for i in range(count):
        n = offset + i
        path = os.path.join(folder, f"m{n}.off")
        subprocess.run([binary, "generate", "--shape", "creature", "--limbs", str(2 + n % 6), "--species", str(n % 4),
                        "--pose", str(n), "--vertices", "2000", "-o", path], check=True, capture_output=True)
        paths.append(path)
    return paths


def percentile(values, p):
    values = sorted(values)
    return values[min(len(values) - 1, int(round(p / 100.0 * (len(values) - 1))))]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("--base", type=int, default=100)
    ap.add_argument("--ingest", type=int, default=200)
    ap.add_argument("--port", type=int, default=18431)
    args = ap.parse_args()
    scratch = tempfile.mkdtemp(prefix="topomatch-sdi-")
    try:
        base = generate(args.binary, scratch, args.base, 0)
        more = generate(args.binary, scratch, args.ingest, args.base)
        db = os.path.join(scratch, "models.db")
        subprocess.run([args.binary, "ingest", "--quiet", "--db", db] + base, check=True, capture_output=True)
        token = os.path.join(scratch, "token")
        with open(token, "w") as f:
            f.write("bench-token\n")
        server = subprocess.Popen([args.binary, "serve", "--db", db, "--create", "--port", str(args.port), "--threads", "2",
                                   "--admin-token-file", token], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            for _ in range(200):
                try:
                    c = http.client.HTTPConnection("127.0.0.1", args.port, timeout=5)
                    c.request("GET", "/api/v1/healthz")
                    if c.getresponse().status == 200:
                        break
                except OSError:
                    time.sleep(0.05)
            ids = list(range(1, args.base + 1))

            def search_loop(stop, explain, out):
                c = http.client.HTTPConnection("127.0.0.1", args.port, timeout=30)
                rng = random.Random(7)
                while not stop.is_set():
                    path = f"/api/v1/models/{rng.choice(ids)}/similar?k=10" + ("&explain=1" if explain else "")
                    t0 = time.perf_counter()
                    c.request("GET", path)
                    r = c.getresponse()
                    r.read()
                    out.append((time.perf_counter() - t0) * 1000.0)
                    if r.status != 200:
                        raise SystemExit(f"search answered {r.status}")

            def phase(explain, ingesting, seconds=6.0):
                lat, stop = [], threading.Event()
                t = threading.Thread(target=search_loop, args=(stop, explain, lat))
                t.start()
                if ingesting:
                    c = http.client.HTTPConnection("127.0.0.1", args.port, timeout=120)
                    t0 = time.perf_counter()
                    for path in more:
                        with open(path, "rb") as f:
                            body = f.read() + f"# {explain}\n".encode()
                        c.request("POST", "/api/v1/admin/models?name=" + os.path.basename(path), body=body,
                                  headers={"Authorization": "Bearer bench-token"})
                        r = c.getresponse()
                        r.read()
                        if r.status not in (200, 201):
                            raise SystemExit(f"ingest answered {r.status}")
                    took = time.perf_counter() - t0
                else:
                    time.sleep(seconds)
                    took = seconds
                stop.set()
                t.join()
                return lat, took

            for explain in (False, True):
                for ingesting in (False, True):
                    lat, took = phase(explain, ingesting)
                    label = f"similar{' explain=1' if explain else ''}, {'during ingest of ' + str(len(more)) if ingesting else 'idle'}"
                    print(f"{label}: {len(lat)} searches in {took:.1f} s, p50 {statistics.median(lat):.2f} ms, "
                          f"p99 {percentile(lat, 99):.2f} ms, max {max(lat):.2f} ms")
        finally:
            server.send_signal(signal.SIGTERM)
            server.wait(timeout=60)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    main()
