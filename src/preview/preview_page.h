// The page the live preview serves at "/": it polls /status twice a second, loads a new
// /image.png whenever a pass has brought a new image (or the exposure slider moved), and posts
// /stop from its button. Self-contained (no scripts or styles from elsewhere), so it works on a
// machine without internet access. The body's data- attributes say what the page has shown, for
// tests in a headless browser.
#pragma once

namespace neumann {

inline constexpr const char* preview_page_html = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>neumann preview</title>
<style>
  body { font: 14px system-ui, sans-serif; background: #1e1e1e; color: #ddd; margin: 16px; }
  h1 { font-size: 16px; font-weight: 600; margin: 0 0 8px; }
  #image { image-rendering: pixelated; background: #000; display: block; margin: 8px 0; max-width: 100%; }
  .row { display: flex; gap: 16px; align-items: center; flex-wrap: wrap; margin: 6px 0; }
  progress { width: 320px; }
  button { font: inherit; padding: 4px 14px; }
  #state { font-weight: 600; }
  .dim { color: #999; }
</style>
</head>
<body data-image-version="0" data-images-loaded="0" data-state="">
<h1 id="title">neumann</h1>
<div class="row">
  <progress id="progress" max="1" value="0"></progress>
  <span id="percent">0 %</span>
  <span id="state">connecting</span>
</div>
<div class="row dim">
  <span>spp <span id="spp">0</span></span>
  <span><span id="sps">0</span> samples/s</span>
  <span>elapsed <span id="elapsed">0 s</span></span>
  <span>ETA <span id="eta">-</span></span>
  <span id="status"></span>
</div>
<div class="row">
  <label for="exposure">exposure</label>
  <input id="exposure" type="range" min="-8" max="8" step="0.1" value="0">
  <span id="exposure-value">+0.0</span> stops
  <button id="stop">Stop and write</button>
</div>
<img id="image" alt="the image as it converges">
<script>
'use strict';
const $ = id => document.getElementById(id);
const img = $('image');
let shown = -1, shownExposure = null, loading = false, ended = false;

function seconds(s) {
  if (!(s >= 0) || !isFinite(s)) return '-';
  if (s < 60) return s.toFixed(1) + ' s';
  const m = Math.floor(s / 60);
  return m < 60 ? m + ' min ' + Math.round(s - 60 * m) + ' s' : Math.floor(m / 60) + ' h ' + (m % 60) + ' min';
}
function number(x) {
  return x >= 1e6 ? (x / 1e6).toFixed(2) + ' M' : x >= 1e3 ? (x / 1e3).toFixed(1) + ' k' : x.toFixed(0);
}
function loadImage(version) {
  const exposure = $('exposure').value;
  if (loading || (version === shown && exposure === shownExposure)) return;
  loading = true;
  const next = new Image();
  next.onload = () => {
    img.src = next.src;
    img.width = next.naturalWidth; img.height = next.naturalHeight;
    shown = version; shownExposure = exposure; loading = false;
    document.body.dataset.imageVersion = String(version);
    document.body.dataset.imagesLoaded = String(Number(document.body.dataset.imagesLoaded) + 1);
    if (!ended) loadImage(Number(document.body.dataset.latest || version));
  };
  next.onerror = () => { loading = false; };
  next.src = '/image.png?exposure=' + encodeURIComponent(exposure) + '&version=' + version;
}
async function poll() {
  try {
    const r = await fetch('/status', {cache: 'no-store'});
    const s = await r.json();
    $('title').textContent = s.scene + ' \u2014 ' + s.integrator + ', ' + s.width + '\u00d7' + s.height;
    $('progress').value = s.fraction;
    $('percent').textContent = (100 * s.fraction).toFixed(1) + ' %';
    $('spp').textContent = s.target_spp > 0 ? s.spp + ' / ' + s.target_spp : String(s.spp);
    $('sps').textContent = number(s.samples_per_second);
    $('elapsed').textContent = seconds(s.elapsed_s);
    $('eta').textContent = s.state === 'rendering' ? seconds(s.eta_s) : '-';
    $('status').textContent = s.status;
    $('state').textContent = s.state;
    document.body.dataset.state = s.state;
    document.body.dataset.spp = String(s.spp);
    document.body.dataset.latest = String(s.image_version);
    if (s.state !== 'rendering') $('stop').disabled = true;
    if (s.image_version > 0) loadImage(s.image_version);
  } catch (e) {
    // The server ends with the render: keep the last image.
    ended = true;
    $('state').textContent = 'the render has ended (the server has closed)';
    document.body.dataset.state = 'closed';
    $('stop').disabled = true;
    return;
  }
  setTimeout(poll, 500);
}
$('exposure').addEventListener('input', () => {
  const v = Number($('exposure').value);
  $('exposure-value').textContent = (v >= 0 ? '+' : '') + v.toFixed(1);
  if (shown > 0) loadImage(shown);
});
$('stop').addEventListener('click', async () => {
  $('stop').disabled = true;
  try { await fetch('/stop', {method: 'POST'}); } catch (e) {}
  $('state').textContent = 'stopping after this pass';
});
poll();
</script>
</body>
</html>
)html";

}  // namespace neumann
