// JSON-RPC 2.0 over the controller's WebSocket (/rpc on the page's own host),
// the same methods any client calls. Reconnects by itself (0.25 s, doubling
// to 2 s) when the connection drops or `serve` restarts; calls in flight when
// it drops are rejected with code 0.
export class Rpc {
  constructor(url, handlers) {
    this.url = url;
    this.h = handlers;
    this.next = 1;
    this.pending = new Map();
    this.delay = 250;
    this.ws = null;
    this.connect();
  }

  connect() {
    const ws = new WebSocket(this.url);
    this.ws = ws;
    ws.onopen = () => {
      this.delay = 250;
      this.h.open?.();
    };
    ws.onmessage = (ev) => this.message(ev.data);
    ws.onclose = () => {
      if (this.ws !== ws) return;
      this.failAll("connection lost");
      this.h.close?.();
      setTimeout(() => this.connect(), this.delay);
      this.delay = Math.min(this.delay * 2, 2000);
    };
  }

  // Closes for good (the page is left): no reconnection until connect() again.
  close() {
    const ws = this.ws;
    this.ws = null;
    this.failAll("page closed");
    if (ws) ws.close(1000, "page left");
  }

  get open() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN;
  }

  message(text) {
    let m;
    try {
      m = JSON.parse(text);
    } catch {
      return;
    }
    if (m.id !== undefined && m.id !== null && this.pending.has(m.id)) {
      const p = this.pending.get(m.id);
      this.pending.delete(m.id);
      if (m.error) p.reject(m.error);
      else p.resolve(m.result);
    } else if (m.method) {
      this.h.note?.(m.method, m.params);
    }
  }

  // Resolves with the result; rejects with the JSON-RPC error object {code, message, data}.
  call(method, params = {}) {
    return new Promise((resolve, reject) => {
      if (!this.open) return reject({ code: 0, message: `${method}: not connected to the controller` });
      const id = this.next++;
      this.pending.set(id, { resolve, reject });
      this.ws.send(JSON.stringify({ jsonrpc: "2.0", id, method, params }));
    });
  }

  failAll(why) {
    for (const p of this.pending.values()) p.reject({ code: 0, message: why });
    this.pending.clear();
  }
}
