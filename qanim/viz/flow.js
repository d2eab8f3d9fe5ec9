// The page's side of qanim.viz.flow, the one flow-control protocol of qanim's widgets: the
// sender numbers its messages; whoever draws them acknowledges {drawn: n}, the number of the
// last one drawn; the sender keeps at most WINDOW unacknowledged, a newer value waits
// meanwhile, replacing an older waiting one, and after STALL_MS without an acknowledgement
// the sender stops waiting. Used by slider.js (joined to it: slider.py) and by
// live_scene.src.js (imported: bundled).

export const WINDOW = 2;
export const STALL_MS = 1000;

// The sending side: send(value, number) sends a value with its number. Returns offer(value),
// which sends it or keeps it waiting, and acknowledged(number), for the drawer's answer.
export function sender(send) {
  let number = 0, drawn = 0, waiting = null, stall = null;
  const transmit = () => {
    if (waiting !== null && number - drawn < WINDOW) {
      number += 1;
      send(waiting.value, number);
      waiting = null;
    }
    clearTimeout(stall);
    stall = waiting === null ? null : setTimeout(() => { drawn = number; transmit(); }, STALL_MS);
  };
  return {
    offer(value) {
      waiting = { value };
      transmit();
    },
    acknowledged(message) {
      if (message && Number.isInteger(message.drawn)) {
        drawn = Math.max(drawn, Math.min(message.drawn, number));
        transmit();
      }
    },
  };
}

// The drawing side: send(message) reaches the sender. Returns drew(number), called after each
// drawing; it acknowledges the messages up to `number` once (a drawing of nothing new, such as
// a turned camera's, sends nothing).
export function acknowledger(send) {
  let acknowledged = 0;
  return (number) => {
    if (number > acknowledged) {
      acknowledged = number;
      send({ drawn: number });
    }
  };
}
