"use strict";
(function () {
  const $ = (s) => document.querySelector(s);
  const $$ = (s) => Array.from(document.querySelectorAll(s));

  // Annotations: one button folds them all, a click folds one group.
  const toggle = $("#ann-toggle");
  if (toggle) {
    toggle.addEventListener("click", () => {
      const fold = toggle.getAttribute("aria-pressed") !== "true";
      $$("#code .ann").forEach((g) => g.classList.toggle("folded", fold));
      toggle.setAttribute("aria-pressed", String(fold));
      toggle.textContent = toggle.textContent.replace(fold ? "Fold" : "Show", fold ? "Show" : "Fold");
    });
  }
  $$(".ann").forEach((g) => g.addEventListener("click", () => g.classList.toggle("folded")));

  // Tabs of the learning curve.
  $$(".tab").forEach((t) =>
    t.addEventListener("click", () => {
      $$(".tab").forEach((u) => {
        u.classList.toggle("on", u === t);
        const pane = document.getElementById(u.dataset.tab);
        if (pane) pane.hidden = u !== t;
      });
    })
  );

  // Sortable tables: a click on a heading sorts by that column, a second click reverses.
  $$("table.sortable").forEach((table) => {
    const heads = Array.from(table.tHead.rows[0].cells);
    heads.forEach((th, col) =>
      th.addEventListener("click", () => {
        const numeric = th.dataset.type === "n";
        const dir = th.dataset.dir === "asc" ? -1 : 1;
        heads.forEach((h) => delete h.dataset.dir);
        th.dataset.dir = dir === 1 ? "asc" : "desc";
        const body = table.tBodies[0];
        const key = (row) => {
          const c = row.cells[col];
          const v = c.dataset.v !== undefined ? c.dataset.v : c.textContent;
          return numeric ? parseFloat(v) : v;
        };
        const rows = Array.from(body.rows);
        rows.sort((a, b) => {
          const x = key(a), y = key(b);
          return (x < y ? -1 : x > y ? 1 : 0) * dir;
        });
        body.append(...rows);
      })
    );
  });

  // The player: an episode's animated SVG (a SMIL animation), paused and sought frame by frame.
  const stage = $("#stage");
  if (!stage) return;
  const scrub = $("#scrub"), label = $("#frame"), play = $("#play"), speed = $("#speed");
  let svg = null, frames = 1, dt = 1, frame = 0, timer = null, current = -1;

  function show(k) {
    frame = Math.max(0, Math.min(frames - 1, k));
    // A little past the frame's key time, so that rounding never shows the one before.
    if (svg && svg.setCurrentTime) svg.setCurrentTime(frame * dt + dt * 0.05);
    scrub.value = String(frame);
    label.textContent = "frame " + (frame + 1) + " / " + frames;
  }
  function pause() {
    if (timer !== null) clearInterval(timer);
    timer = null;
    play.textContent = "▶ play";
  }
  function start() {
    if (frames < 2) return;
    if (frame >= frames - 1) show(0);
    const ms = Math.max(15, (dt * 1000) / parseFloat(speed.value));
    timer = setInterval(() => {
      if (frame >= frames - 1) pause();
      else show(frame + 1);
    }, ms);
    play.textContent = "❚❚ pause";
  }
  function load(k) {
    const t = document.getElementById("anim-" + k);
    if (!t) return;
    pause();
    current = k;
    stage.replaceChildren(t.content.cloneNode(true));
    svg = stage.querySelector("svg");
    if (svg && svg.pauseAnimations) svg.pauseAnimations();
    frames = Math.max(1, parseInt(t.dataset.frames, 10) || 1);
    dt = parseFloat(t.dataset.dt) || 1;
    scrub.max = String(frames - 1);
    $("#ptitle").textContent = t.dataset.label || "";
    $("#rerun").textContent = t.dataset.rerun || "";
    $$(".ep").forEach((e) => e.classList.toggle("sel", e.dataset.ep === String(k)));
    show(0);
  }

  play.addEventListener("click", () => (timer === null ? start() : pause()));
  $("#next").addEventListener("click", () => { pause(); show(frame + 1); });
  $("#prev").addEventListener("click", () => { pause(); show(frame - 1); });
  scrub.addEventListener("input", () => { pause(); show(parseInt(scrub.value, 10)); });
  speed.addEventListener("change", () => { if (timer !== null) { pause(); start(); } });
  $$("[data-ep]").forEach((b) =>
    b.addEventListener("click", () => {
      load(parseInt(b.dataset.ep, 10));
      if (b.classList.contains("go")) $("#player").scrollIntoView({ block: "nearest" });
    })
  );
  document.addEventListener("keydown", (e) => {
    if (current < 0 || e.target.closest("input, select, textarea, button")) return;
    if (e.key === " ") { e.preventDefault(); timer === null ? start() : pause(); }
    else if (e.key === "ArrowRight") { pause(); show(frame + 1); }
    else if (e.key === "ArrowLeft") { pause(); show(frame - 1); }
  });
  load(0);
})();
