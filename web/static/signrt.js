// signrt.js: loads the player (miniquad's gl.js, signrt-web.wasm, the dictionary default.sign)
// and wraps the wasm's exported functions (web/src/wasm.rs). Everything is fetched once, at load;
// after that the page needs no network. Load gl.js before this file.
"use strict";

const signrt = (() => {
  const encoder = new TextEncoder();
  const decoder = new TextDecoder();
  let loadError = null;

  function put(bytes) {
    const ptr = wasm_exports.signrt_inbox(bytes.length);
    // A view made after the call: the inbox may have grown the memory.
    new Uint8Array(wasm_memory.buffer, ptr, bytes.length).set(bytes);
  }

  function outbox() {
    const ptr = wasm_exports.signrt_outbox();
    const len = wasm_exports.signrt_outbox_len();
    return decoder.decode(new Uint8Array(wasm_memory.buffer, ptr, len));
  }

  // Call export `name` with `input` (a string or bytes) in the inbox; the outbox's text back, or
  // an Error with the outbox's message.
  function call(name, input) {
    if (typeof wasm_exports === "undefined") {
      throw new Error(loadError || "the player is not loaded yet");
    }
    if (input !== undefined) {
      put(typeof input === "string" ? encoder.encode(input) : input);
    }
    const rc = wasm_exports[name]();
    const text = outbox();
    if (rc !== 0) throw new Error(text);
    return text;
  }

  const api = {
    // Fetch the dictionary, then the wasm; resolves when the first frame is drawn.
    start(archiveUrl = "default.sign", wasmUrl = "signrt-web.wasm") {
      return fetch(archiveUrl)
        .then((r) => {
          if (!r.ok) throw new Error(`${archiveUrl}: HTTP ${r.status}`);
          return r.arrayBuffer();
        })
        .then((buffer) => {
          const bytes = new Uint8Array(buffer);
          miniquad_add_plugin({
            name: "signrt",
            version: 1,
            // After the wasm is instantiated and before its main: the stage needs the archive.
            on_init() {
              try {
                call("signrt_set_archive", bytes);
              } catch (e) {
                loadError = e.message;
              }
            },
          });
          load(wasmUrl);
          return new Promise((resolve, reject) => {
            const started = performance.now();
            const poll = () => {
              if (loadError) return reject(new Error(loadError));
              if (typeof wasm_exports !== "undefined") {
                const s = api.status();
                if (s.error && !s.ready) return reject(new Error(s.error));
                if (s.ready) return resolve(s);
              }
              if (performance.now() - started > 60000) {
                return reject(new Error("the player did not start within 60 s"));
              }
              setTimeout(poll, 30);
            };
            poll();
          });
        });
    },
    // One JSON object of commands: {play: "text"}, {sign: index}, {speed: 1.5}, {view: "side"},
    // {mirror: true}, {subtitles: false}, {loop: true}, {pause: true}, {toggle_pause: true},
    // {replay: true}, {spell_rejected: true}, {mouthing: "reduced"}; several keys at once apply
    // settings first.
    command(obj) {
      call("signrt_command", JSON.stringify(obj));
    },
    status() {
      return JSON.parse(call("signrt_status"));
    },
    entries() {
      return JSON.parse(call("signrt_entries"));
    },
    // Set one verdict ({gloss, verdict: "right"|"wrong"|"unsure"|"", comment, reviewer, date});
    // returns the review file's new text.
    reviewSet(v) {
      return call("signrt_review_set", JSON.stringify(v));
    },
    // Replace the session's verdicts with a review file's text; returns how many it holds.
    reviewLoad(text) {
      return Number(call("signrt_review_load", text));
    },
    reviewToml() {
      return call("signrt_review_toml");
    },
    reviewJson() {
      return JSON.parse(call("signrt_review_json"));
    },
    bench(frames) {
      wasm_exports.signrt_bench(frames);
    },
    // The WebGL renderer's name (the unmasked one where the browser tells it).
    glRenderer() {
      const ext = gl.getExtension("WEBGL_debug_renderer_info");
      const r = ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
      return `${gl.getParameter(gl.VERSION)}, ${r}`;
    },
    // Whether the canvas's context antialiases (multisamples) what is drawn.
    antialias() {
      return gl.getContextAttributes().antialias;
    },
    // Samples per pixel of the canvas (1 without antialiasing).
    samples() {
      return Math.max(1, gl.getParameter(gl.SAMPLES));
    },
    // The benchmark sentence of `signrt bench`: the first 20 glosses that are not letters or
    // numbers, separated by spaces.
    benchSentence() {
      return api
        .entries()
        .map((e) => e.gloss)
        .filter((g) => !/^[A-Za-z0-9]+$/.test(g))
        .slice(0, 20)
        .join(" ");
    },
  };
  return api;
})();

// URL parameters shared by both pages: a boolean is 1/0, true/false, yes/no, on/off.
function signrtFlag(params, name) {
  if (!params.has(name)) return null;
  const v = params.get(name).trim().toLowerCase();
  if (["", "1", "true", "yes", "on"].includes(v)) return true;
  if (["0", "false", "no", "off"].includes(v)) return false;
  return null;
}
