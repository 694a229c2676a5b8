#!/usr/bin/env python3
"""CPU time the server spends on one query upload that runs out of the CPU budget.

For each --query-cpu-ms in 100, 300, 1000 starts `topomatch serve --threads 1` and sends
generated tori of 160,000, 57,600 and 19,600 vertices to /search and /mesh, printing the
status and the serving process's CPU time for each (/proc/PID/stat), so that the overrun past
the budget can be read off.

Usage: tests/bench/budget_overrun.py BINARY
"""
import http.client, json, os, shutil, subprocess, sys, tempfile, time

B = sys.argv[1]
port = 18531
def torus_off(R, r_):
    import math
    v=[];f=[]
    for i in range(R):
        for j in range(r_):
            a=2*math.pi*i/R; b=2*math.pi*j/r_
            v.append("%f %f %f"%((2+0.7*math.cos(b))*math.cos(a),(2+0.7*math.cos(b))*math.sin(a),0.7*math.sin(b)))
    for i in range(R):
        for j in range(r_):
            a=i*r_+j; b=((i+1)%R)*r_+j; c=((i+1)%R)*r_+(j+1)%r_; d=i*r_+(j+1)%r_
            f.append("3 %d %d %d"%(a,b,c)); f.append("3 %d %d %d"%(a,c,d))
    return ("OFF\n%d %d 0\n"%(len(v),len(f))+"\n".join(v)+"\n"+"\n".join(f)+"\n").encode()
def cpu(pid):
    s=open("/proc/%d/stat"%pid).read().split(")")[1].split()
    return (int(s[11])+int(s[12]))/os.sysconf("SC_CLK_TCK")
scratch = tempfile.mkdtemp(prefix="topomatch-budget-")
for budget in [100, 300, 1000]:
    db=os.path.join(scratch, "o.db")
    if os.path.exists(db): os.remove(db)
    srv=subprocess.Popen([B,"serve","--db",db,"--create","--port",str(port),"--query-cpu-ms",str(budget),"--threads","1"],stdout=subprocess.DEVNULL,stderr=subprocess.DEVNULL)
    time.sleep(1.2)
    try:
        for name,mesh in [("torus 160k",torus_off(400,400)),("torus 57.6k",torus_off(240,240)),("torus 19k",torus_off(140,140))]:
            for ep in ["/api/v1/search","/api/v1/mesh"]:
                c=http.client.HTTPConnection("127.0.0.1",port,timeout=300)
                t0=cpu(srv.pid)
                c.request("POST",ep+"?format=off",body=mesh); r=c.getresponse(); body=r.read()
                used=cpu(srv.pid)-t0
                msg=json.loads(body).get("error",{}).get("message","")[:80] if r.status!=200 else ""
                print(f"budget {budget:5d} ms  {name:12s} {ep:16s} {r.status} cpu {used*1000:7.0f} ms  {msg}")
    finally:
        srv.terminate(); srv.wait()
shutil.rmtree(scratch, ignore_errors=True)
