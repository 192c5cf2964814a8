#!/usr/bin/env python3
"""What an editor shows for a scenario file: starts yaml-language-server
(the server of VS Code's and other editors' YAML support) over stdio, opens
each file as an editor would, and prints the diagnostics it publishes. The
schema comes from the file's own `# yaml-language-server: $schema=` line.

  diagnostics.py SERVER FILE...   prints FILE:LINE:COL: message, one a line;
                                  "FILE: no diagnostics" for a clean file
"""
import json, os, subprocess, sys, time

server, files = sys.argv[1], sys.argv[2:]
p = subprocess.Popen([server, "--stdio"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)


def send(msg):
    body = json.dumps(msg).encode()
    p.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
    p.stdin.flush()


def read():
    length = 0
    while True:
        line = p.stdout.readline()
        if not line:
            sys.exit("diagnostics.py: the server ended")
        if line in (b"\r\n", b"\n"):
            break
        if line.lower().startswith(b"content-length:"):
            length = int(line.split(b":")[1])
    return json.loads(p.stdout.read(length))


send({"jsonrpc": "2.0", "id": 1, "method": "initialize",
      "params": {"processId": os.getpid(), "rootUri": None, "capabilities": {"textDocument": {"publishDiagnostics": {}}}}})
while read().get("id") != 1:
    pass
send({"jsonrpc": "2.0", "method": "initialized", "params": {}})
send({"jsonrpc": "2.0", "method": "workspace/didChangeConfiguration",
      "params": {"settings": {"yaml": {"validate": True, "schemaStore": {"enable": False}}}}})
pending = {}
for i, f in enumerate(files):
    uri = "file://" + os.path.abspath(f)
    pending[uri] = f
    send({"jsonrpc": "2.0", "method": "textDocument/didOpen",
          "params": {"textDocument": {"uri": uri, "languageId": "yaml", "version": 1, "text": open(f).read()}}})
got = {}
deadline = time.time() + 60
while len(got) < len(pending) and time.time() < deadline:
    m = read()
    if m.get("method") == "textDocument/publishDiagnostics" and m["params"]["uri"] in pending:
        got[m["params"]["uri"]] = m["params"]["diagnostics"]
    elif "id" in m and "method" in m:  # a request from the server (configuration): answer it
        send({"jsonrpc": "2.0", "id": m["id"], "result": [{"validate": True}] * len(m["params"].get("items", [1]))})
p.kill()
code = 0
for uri, f in pending.items():
    if uri not in got:
        print(f"{f}: the server published no diagnostics within 60 s")
        code = 1
        continue
    if not got[uri]:
        print(f"{f}: no diagnostics")
    for d in got[uri]:
        r = d["range"]["start"]
        print(f"{f}:{r['line'] + 1}:{r['character'] + 1}: {d['message']}")
sys.exit(code)
