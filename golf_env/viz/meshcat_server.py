"""The meshcat server process, bound to the loopback interface only.

``python -m golf_env.viz.meshcat_server --zmq-port P --web-port Q`` runs meshcat-python's ZMQ/web
bridge with both of its sockets on 127.0.0.1 (meshcat-python 0.3.2 binds its ZMQ socket to the host
it is given but its web server to every interface: here the web server is given the address too).
It prints ``zmq_url=...`` and ``web_url=...`` as meshcat's own server does, then serves until
killed. ``golf_env.viz.meshcat.MeshcatServer`` starts it and owns the process.
"""

from __future__ import annotations

import argparse

HOST = "127.0.0.1"


def main(argv=None) -> None:
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class LoopbackBridge(ZMQWebSocketBridge):
        def make_app(self):
            app = super().make_app()
            listen = app.listen
            app.listen = lambda port, **kw: listen(port, address=HOST, **kw)  # not every interface
            return app

    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--zmq-port", type=int, required=True)
    p.add_argument("--web-port", type=int, required=True)
    a = p.parse_args(argv)
    bridge = LoopbackBridge(zmq_url=f"tcp://{HOST}:{a.zmq_port}", host=HOST, port=a.web_port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:  # pragma: no cover
        pass


if __name__ == "__main__":
    main()
