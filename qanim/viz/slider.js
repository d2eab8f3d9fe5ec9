// The browser side of qanim.viz.slider.Slider (an anywidget): a range input that streams
// its values to the kernel as custom messages, under qanim.viz.flow's protocol: numbered, at
// most WINDOW waiting in the kernel for a drawing, a newer value waiting here meanwhile in
// place of older ones (an ipywidgets slider holds every new value until the kernel is idle).
// The kernel acknowledges the number of the last value it has drawn (or, for a slider no
// explorer draws, received). slider.py appends this file to flow.js, whose `sender` it uses.

function decimals(format, step) {
  const fixed = /\.(\d+)f$/.exec(format || "");
  if (fixed) return Number(fixed[1]);
  const text = String(step);
  return text.includes(".") ? text.length - text.indexOf(".") - 1 : 0;
}

function render({ model, el }) {
  el.classList.add("qanim-slider-box");
  const label = document.createElement("label");
  const input = document.createElement("input");
  const readout = document.createElement("span");
  input.type = "range";
  input.className = "qanim-slider";
  input.setAttribute("role", "slider");
  readout.className = "qanim-slider-readout";
  label.append(document.createElement("span"), input, readout);
  el.append(label);

  let sent = model.get("value");
  const show = (value) => {
    readout.textContent = Number(value).toFixed(
      decimals(model.get("readout_format"), model.get("step")),
    );
    input.setAttribute("aria-valuenow", String(value));
  };
  const sync = () => {
    label.firstChild.textContent = model.get("description");
    for (const key of ["min", "max", "step"]) {
      input[key] = String(model.get(key));
      input.setAttribute(`aria-value${key}`, String(model.get(key)));
    }
    input.value = String(model.get("value"));
    sent = model.get("value");
    show(sent);
  };
  const flow = sender((value, number) => model.send({ value, number }));
  model.on("msg:custom", flow.acknowledged);
  const stream = () => {
    const value = Number(input.value);
    if (value === sent) return;
    sent = value;
    show(value);
    model.set("value", value); // frontend links (jslink) follow; no state message is sent
    flow.offer(value);
  };

  // The keys a slider takes, handled here (not by the browser) so that each press streams
  // exactly one step, whatever dispatched it.
  const keys = { ArrowRight: 1, ArrowUp: 1, ArrowLeft: -1, ArrowDown: -1, PageUp: 10, PageDown: -10 };
  input.addEventListener("keydown", (event) => {
    const step = model.get("step");
    let value = Number(input.value);
    if (event.key in keys) value += keys[event.key] * step;
    else if (event.key === "Home") value = model.get("min");
    else if (event.key === "End") value = model.get("max");
    else return;
    event.preventDefault();
    input.value = String(value); // the browser clamps and rounds to the step
    stream();
  });
  // While the pointer drags: every value, or (continuous_update false) only where it lets go.
  input.addEventListener("input", () =>
    model.get("continuous_update") ? stream() : show(Number(input.value)),
  );
  input.addEventListener("change", stream);
  model.on("change:value", () => {
    if (model.get("value") !== sent) sync();
  });
  model.on("change:min change:max change:step change:description change:readout_format", sync);
  sync(); // anywidget removes these listeners with the view
}

export default { render };
