"""A tiny static server for web/ on 127.0.0.1 with the right type for .wasm, serving the
precompressed files that scripts/build-web.sh writes.

For a request of `X` when `X.br` (or `X.gz`) exists beside it and the browser accepts that
encoding (`Accept-Encoding`), the compressed file is sent with `Content-Encoding: br` (or
`gzip`), the type of `X`, and `Vary: Accept-Encoding`; otherwise `X` itself. Browsers only
advertise `br` over HTTPS, so on http://127.0.0.1 the wasm travels as gzip.

No COOP/COEP headers: the page computes in plain Web Workers and needs no SharedArrayBuffer.

Usage: python3 scripts/serve.py PORT DIR [-q]  (PORT 0 picks a free port and prints it as
`port N` on stdout; -q silences the request log).
"""

import email.utils
import functools
import http.server
import os
import sys


class Handler(http.server.SimpleHTTPRequestHandler):
    extensions_map = {
        **http.server.SimpleHTTPRequestHandler.extensions_map,
        ".wasm": "application/wasm",
        ".js": "text/javascript",
        ".mjs": "text/javascript",
    }

    def end_headers(self):
        self.send_header("Cache-Control", "no-cache")
        super().end_headers()

    def accepted(self):
        """The encodings the client accepts (q=0 excluded)."""
        out = set()
        for part in self.headers.get("Accept-Encoding", "").split(","):
            name, _, params = part.strip().partition(";")
            if params.strip().replace(" ", "") in ("q=0", "q=0.0", "q=0.00", "q=0.000"):
                continue
            if name:
                out.add(name.strip().lower())
        return out

    def send_head(self):
        path = self.translate_path(self.path)
        if os.path.isdir(path):
            return super().send_head()
        accepted = self.accepted()
        for encoding, suffix in (("br", ".br"), ("gzip", ".gz")):
            candidate = path + suffix
            if encoding in accepted and os.path.isfile(candidate) and (
                not os.path.isfile(path) or os.path.getmtime(candidate) >= os.path.getmtime(path)
            ):
                return self.send_encoded(path, candidate, encoding)
        return super().send_head()

    def send_encoded(self, path, candidate, encoding):
        try:
            f = open(candidate, "rb")
        except OSError:
            self.send_error(404, "File not found")
            return None
        try:
            fs = os.fstat(f.fileno())
            self.send_response(200)
            self.send_header("Content-Type", self.guess_type(path))
            self.send_header("Content-Encoding", encoding)
            self.send_header("Vary", "Accept-Encoding")
            self.send_header("Content-Length", str(fs.st_size))
            self.send_header("Last-Modified", email.utils.formatdate(fs.st_mtime, usegmt=True))
            self.end_headers()
            return f
        except Exception:
            f.close()
            raise

    def log_message(self, fmt, *args):
        if "-q" not in sys.argv:
            super().log_message(fmt, *args)


def main():
    port = int(sys.argv[1]) if len(sys.argv) > 1 else 8080
    root = sys.argv[2] if len(sys.argv) > 2 else "web"
    handler = functools.partial(Handler, directory=root)
    with http.server.ThreadingHTTPServer(("127.0.0.1", port), handler) as httpd:
        if port == 0:
            print(f"port {httpd.server_address[1]}", flush=True)
        httpd.serve_forever()


if __name__ == "__main__":
    main()
