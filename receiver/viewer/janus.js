// Watching a Janus streaming mountpoint over the Janus HTTP API: create a
// session, attach janus.plugin.streaming, `watch` the mountpoint, answer
// Janus's offer, `start`, keep alive. Kept apart from three.js so that the
// page starts this handshake while three.js and the head are still loading.
//
// watch(url, mountpoint, { onMessage, mark, onError }) returns at once;
// onMessage(text) gets every data-channel message (Janus 1.1 relays the
// datagrams as binary messages; they are decoded as UTF-8), mark(name)
// the time of each step, onError(error) the first failure.

export function watch(url, mountpoint, { onMessage, mark = () => {}, onError = () => {} }) {
  let transactions = 0;
  async function api(path, body) {
    const r = await fetch(url + path, {
      method: 'POST',
      body: JSON.stringify({ ...body, transaction: `t${++transactions}` }),
    });
    const reply = await r.json();
    if (reply.janus === 'error') throw new Error(`janus: ${reply.error.reason}`);
    return reply;
  }

  // Janus trickles its candidates (full-trickle): they can come before the
  // offer is applied, and wait for it.
  let pc = null, remote = null;
  const pending = [];
  const addCandidate = (c) => pc.addIceCandidate(c).catch(onError);
  async function onEvent(ev) {
    if (ev.janus === 'trickle' && ev.candidate) {
      if (ev.candidate.completed) return;  // ICE needs no end-of-candidates
      if (remote) addCandidate(ev.candidate); else pending.push(ev.candidate);
      return;
    }
    const result = ev.plugindata && ev.plugindata.data;
    if (result && result.error) throw new Error(`streaming: ${result.error}`);
    if (ev.jsep && ev.jsep.type === 'offer') {
      mark('offer');
      remote = pc.setRemoteDescription(ev.jsep);
      await remote;
      pending.splice(0).forEach(addCandidate);
      const answer = await pc.createAnswer();
      await pc.setLocalDescription(answer);
      mark('answer');
      // Not awaited: ICE and DTLS run while Janus acknowledges.
      api(at, { janus: 'message', body: { request: 'start' }, jsep: { type: answer.type, sdp: answer.sdp } })
        .then(() => mark('start_acked'), onError);
    }
  }

  const created = api('', { janus: 'create' });
  mark('janus_create');
  // The peer connection and its data channel are made while the first
  // request is on its way, long before the offer. No ICE servers: host
  // candidates are enough on a LAN or loopback, and a STUN lookup would
  // only delay gathering.
  pc = new RTCPeerConnection({ iceServers: [] });
  const decoder = new TextDecoder();
  const listen = (channel) => {
    channel.binaryType = 'arraybuffer';
    channel.onopen = () => mark('channel_open');
    channel.onmessage = (m) => onMessage(typeof m.data === 'string' ? m.data : decoder.decode(m.data));
  };
  pc.ondatachannel = (e) => listen(e.channel);
  pc.onconnectionstatechange = () => mark('pc_' + pc.connectionState);
  pc.oniceconnectionstatechange = () => mark('ice_' + pc.iceConnectionState);
  // Janus relays on the association the browser opens; a channel of our
  // own makes the browser open it (Janus's own client library does the same).
  listen(pc.createDataChannel('mimic-viewer'));
  let at = null;  // `/${session}/${handle}`; set before the offer can come
  pc.onicecandidate = (e) => {
    const candidate = e.candidate
      ? { candidate: e.candidate.candidate, sdpMid: e.candidate.sdpMid, sdpMLineIndex: e.candidate.sdpMLineIndex }
      : { completed: true };
    api(at, { janus: 'trickle', candidate }).catch(onError);
  };

  (async () => {
    const session = (await created).data.id;
    mark('janus_session');
    // The long poll runs from the session's start, so no event waits for it.
    (async () => {
      for (;;) {
        const r = await fetch(`${url}/${session}?maxev=5&rid=${Date.now()}`);
        const evs = await r.json();
        for (const ev of Array.isArray(evs) ? evs : [evs]) await onEvent(ev);
      }
    })().catch(onError);
    setInterval(() => api(`/${session}`, { janus: 'keepalive' }).catch(() => {}), 25000);
    const handle = (await api(`/${session}`, { janus: 'attach', plugin: 'janus.plugin.streaming' })).data.id;
    at = `/${session}/${handle}`;
    mark('janus_attached');
    await api(at, { janus: 'message', body: { request: 'watch', id: mountpoint } });
  })().catch(onError);
  return pc;
}
