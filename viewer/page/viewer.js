// The SemanticMesh output viewer (served by `semanticmesh view OUT`, see index.html).
//
// Loads OUT/tileset.json (3D Tiles 1.1: one GLB per building and per remainder tile, under
// levels of detail that merge them (lod/*.glb, refine REPLACE); each
// with EXT_mesh_features feature ids and an EXT_structural_metadata property table of
// class building_part: semantic, component_id, building_id, component) and
// OUT/report.json (the run's report), then
//   - colours the parts by semantic class (a Cesium3DTileStyle) or shows the photo texture;
//   - on a click, shows the picked part and what the report says about it;
//   - lists the rejected and failed placements; a click flies there.
// For the end-to-end test (tests/e2e/check_viewer.mjs) it sets window.viewerReady and
// exposes window.semanticmeshViewer (see the end of this file).
"use strict";

(function () {
  // ---- constants ------------------------------------------------------------------

  // The classes of core/semantic.hpp, in the order of the glTF enum, with their colours.
  const PALETTE = [
    ["Wall", "#d8c7a1"],
    ["Roof", "#b4483a"],
    ["Ground", "#7d7566"],
    ["Window", "#2f8fe0"],
    ["Door", "#8a4fd0"],
    ["Balcony", "#3faa55"],
    ["Unclassified", "#9c9c9c"],
  ];
  const UNCLASSIFIED = "Unclassified";
  const HIGHLIGHT = Cesium.Color.fromCssColorString("#ffd400");
  const FLIGHT_SECONDS = 1.5;
  const VIEW_DISTANCE_M = 20;      // how far in front of a placement the camera stops
  const SETTLE_FRAMES = 3;         // frames in a row with every tile loaded = "loaded"
  const SETTLE_TIMEOUT_MS = 120000;

  // ---- state ----------------------------------------------------------------------

  const state = {
    viewer: null,
    tileset: null,
    report: null,
    index: null,              // lookups into the report, see indexReport
    photo: false,             // true: photo texture, no style
    picked: null,             // the highlighted Cesium3DTileFeature
    lastPick: null,           // the properties shown in #feature
    marker: null,             // the entity marking the last placement flown to
    flight: Promise.resolve(),  // the latest flyToPlacement
    partsSeen: new Map(),     // class -> Set of "building/component_id": each part once, however often loaded
  };

  const $ = (id) => document.getElementById(id);

  function setStatus(text, isError) {
    const status = $("status");
    status.textContent = text;
    status.classList.toggle("error", Boolean(isError));
  }

  // ---- formatting -----------------------------------------------------------------

  function formatValue(value) {
    if (value === undefined || value === null || value === "") return "—";
    if (typeof value === "boolean") return value ? "yes" : "no";
    if (typeof value === "number") {
      if (Number.isInteger(value)) return value.toLocaleString("en-US");
      return Math.abs(value) >= 100 ? value.toFixed(1) : value.toPrecision(4).replace(/\.?0+$/, "");
    }
    return String(value);
  }

  function formatSeconds(value) {
    return typeof value === "number" ? `${value.toFixed(3)} s` : "—";
  }

  function formatPercent(value) {
    return typeof value === "number" ? `${(100 * value).toFixed(1)} %` : "—";
  }

  function element(tag, attributes, ...children) {
    const node = document.createElement(tag);
    for (const [key, value] of Object.entries(attributes || {})) {
      if (key === "class") node.className = value;
      else if (key === "text") node.textContent = value;
      else node.setAttribute(key, value);
    }
    for (const child of children) node.append(child);
    return node;
  }

  // A definition list of [label, field, value] rows; each value is a <dd data-field=...>
  // so that the test (and a reader of the DOM) need not parse labels.
  function definitionList(rows) {
    const list = element("dl");
    for (const [label, field, text] of rows) {
      list.append(element("dt", { text: label }), element("dd", { "data-field": field, text }));
    }
    return list;
  }

  // ---- the Cesium viewer ----------------------------------------------------------

  // True for a software WebGL (SwiftShader, llvmpipe: no GPU), where 4x MSAA costs about
  // 2.5 times the frame time, with a district of buildings in view.
  function softwareRenderer() {
    const canvas = document.createElement("canvas");
    const gl = canvas.getContext("webgl2") || canvas.getContext("webgl");
    if (!gl) return false;
    // RENDERER alone is "WebKit WebGL" in Chromium: the unmasked name says SwiftShader.
    const debug = gl.getExtension("WEBGL_debug_renderer_info");
    const renderer = String(gl.getParameter(debug ? debug.UNMASKED_RENDERER_WEBGL : gl.RENDERER) || "");
    const lose = gl.getExtension("WEBGL_lose_context");
    if (lose) lose.loseContext();  // a context less for the browser to keep
    return /swiftshader|llvmpipe|softpipe|software/i.test(renderer);
  }

  // Offline, as tests/e2e/viewer.html: no Ion token, no base imagery, an ellipsoid for
  // terrain, and none of the widgets that would ask the network for something.
  function createViewer() {
    Cesium.Ion.defaultAccessToken = "";
    const viewer = new Cesium.Viewer("globe", {
      baseLayer: false,
      terrainProvider: new Cesium.EllipsoidTerrainProvider(),
      baseLayerPicker: false, geocoder: false, homeButton: false, sceneModePicker: false,
      navigationHelpButton: false, animation: false, timeline: false, fullscreenButton: false,
      infoBox: false, selectionIndicator: false, skyBox: false, skyAtmosphere: false,
      requestRenderMode: false,
      msaaSamples: softwareRenderer() ? 1 : 4,
    });
    viewer.scene.globe.baseColor = Cesium.Color.fromCssColorString("#30343a");
    viewer.scene.globe.showGroundAtmosphere = false;
    viewer.scene.backgroundColor = Cesium.Color.fromCssColorString("#15171a");
    viewer.scene.renderError.addEventListener((scene, error) => {
      console.error("Cesium stopped rendering:", error);
      setStatus(`Rendering stopped: ${error && error.message ? error.message : error}`, true);
    });
    return viewer;
  }

  // Resolves once every tile the current view needs is loaded, for SETTLE_FRAMES
  // rendered frames in a row: tilesLoaded counts the requests the scheduler throttled
  // too, but the frame a camera move ends in may not have traversed the new view yet.
  function tilesSettled() {
    const { viewer, tileset } = state;
    return new Promise((resolve, reject) => {
      let frames = 0;
      const timer = setTimeout(() => {
        remove();
        reject(new Error(`tiles still loading after ${SETTLE_TIMEOUT_MS / 1000} s`));
      }, SETTLE_TIMEOUT_MS);
      const remove = viewer.scene.postRender.addEventListener(() => {
        frames = tileset.tilesLoaded ? frames + 1 : 0;
        if (frames < SETTLE_FRAMES) return;
        clearTimeout(timer);
        remove();
        resolve();
      });
    });
  }

  // ---- the tileset: style, legend, counts -----------------------------------------

  function semanticStyle() {
    const conditions = PALETTE.map(([name, css]) => [`\${semantic} === '${name}'`, `color('${css}')`]);
    conditions.push(["true", `color('${PALETTE.find(([name]) => name === UNCLASSIFIED)[1]}')`]);
    return new Cesium.Cesium3DTileStyle({ color: { conditions } });
  }

  // Photo: no style, and the highlight tints the texture (HIGHLIGHT multiplies). Classes:
  // the style's colour replaces the texture (REPLACE), or it would be a tinted photo.
  function applyColouring() {
    const { tileset } = state;
    tileset.style = state.photo ? undefined : semanticStyle();
    tileset.colorBlendMode = state.photo ? Cesium.Cesium3DTileColorBlendMode.HIGHLIGHT
                                         : Cesium.Cesium3DTileColorBlendMode.REPLACE;
    const toggle = $("texture-toggle");
    toggle.setAttribute("aria-pressed", String(state.photo));
    toggle.textContent = state.photo ? "Show semantic classes" : "Show photo texture";
    $("classes").classList.toggle("photo", state.photo);
    // Restyling resets every feature's colour on the next frame: highlight again after it.
    if (state.picked) {
      const remove = state.viewer.scene.postRender.addEventListener(() => {
        remove();
        if (state.picked) highlight(state.picked);
      });
    }
  }

  // The contents of a tile: 3D Tiles 1.1 multiple contents have inner contents.
  function leafContents(content) {
    const inner = content && content.innerContents;
    if (inner && inner.length) return inner.flatMap(leafContents);
    return content ? [content] : [];
  }

  // Counts a loaded tile's building parts per class, for the legend: the parts of the
  // full-detail tiles (buildings, remainders) loaded so far, each once. The levels of
  // detail above them (tiles with children) hold the same parts again, or at the
  // coarsest one feature per building, so they are not counted.
  function countTile(tile) {
    if (tile.children && tile.children.length > 0) return;
    for (const content of leafContents(tile.content)) {
      for (let i = 0; i < (content.featuresLength || 0); i += 1) {
        const feature = content.getFeature(i);
        const value = feature.getProperty("semantic");
        const name = value === undefined ? UNCLASSIFIED : String(value);
        if (!state.partsSeen.has(name)) state.partsSeen.set(name, new Set());
        state.partsSeen.get(name).add(`${feature.getProperty("building_id")}/${feature.getProperty("component_id")}`);
      }
    }
    renderLegendCounts();
  }

  function renderLegend() {
    const legend = $("legend");
    legend.replaceChildren();
    for (const [name, css] of PALETTE) {
      legend.append(element("li", { "data-class": name },
        element("span", { class: "swatch", style: `background: ${css}` }),
        element("span", { class: "name", text: name }),
        element("span", { class: "count", title: "building parts in the full-detail tiles loaded so far", text: "" })));
    }
  }

  function renderLegendCounts() {
    const totals = {};
    for (const [name, parts] of state.partsSeen) totals[name] = parts.size;
    for (const item of $("legend").children) {
      const n = totals[item.dataset.class] || 0;
      item.querySelector(".count").textContent = n.toLocaleString("en-US");
    }
  }

  async function loadTileset() {
    const tileset = await Cesium.Cesium3DTileset.fromUrl("tileset.json");
    tileset.tileFailed.addEventListener((error) => {
      console.error(`tile failed to load: ${error.url}: ${error.message}`);
    });
    tileset.tileLoad.addEventListener(countTile);
    tileset.tileUnload.addEventListener((tile) => {
      // An unloaded tile's feature may be the highlighted one: forget it.
      if (state.picked && leafContents(tile.content).includes(state.picked.content)) state.picked = null;
    });
    state.viewer.scene.primitives.add(tileset);
    return tileset;
  }

  function zoomToDistrict() {
    return state.viewer.zoomTo(state.tileset, new Cesium.HeadingPitchRange(0, Cesium.Math.toRadians(-35), 0));
  }

  // ---- the report ------------------------------------------------------------------

  async function loadReport() {
    const response = await fetch("report.json", { cache: "no-store" });
    if (!response.ok) throw new Error(`report.json: HTTP ${response.status}`);
    return response.json();
  }

  // Lookups: placements by id, fused placements by building + group (a component
  // feature's component_id is its placement's group), buildings and tiles by id.
  function indexReport(report) {
    const index = { placements: new Map(), fused: new Map(), buildings: new Map(), tiles: new Map(), issues: [] };
    const addPlacement = (record) => {
      index.placements.set(record.id, record);
      if (record.status === "fused" && record.group) index.fused.set(`${record.building}/${record.group}`, record);
      else if (record.status !== "fused") index.issues.push(record);
    };
    for (const building of report.buildings || []) {
      index.buildings.set(building.id, building);
      for (const record of building.components || []) addPlacement(record);
    }
    for (const record of report.placements_without_building || []) addPlacement(record);
    for (const tile of report.tiles || []) index.tiles.set(tile.tile, tile);
    return index;
  }

  function renderReport(report, index) {
    const panel = $("report");
    panel.querySelector(".hint")?.remove();
    const t = report.totals || {};
    const s = report.seconds || {};

    panel.append(element("h3", { text: "Counts" }), definitionList([
      ["placements", "placements", formatValue(t.placements)],
      ["fused", "fused", formatValue(t.fused)],
      ["rejected", "rejected", formatValue(t.rejected)],
      ["failed", "failed", formatValue(t.failed)],
      ["success rate", "success_rate", formatPercent(t.success_rate)],
      ["as expected", "as_expected",
       t.expected_fuse === undefined ? "—"
         : `${formatValue(t.fused_as_expected)} / ${formatValue(t.expected_fuse)} fused, ` +
           `${formatValue(t.rejected_as_expected)} / ${formatValue(t.expected_reject)} rejected`],
      ["buildings", "buildings", formatValue(t.buildings)],
      ["incomplete buildings", "incomplete_buildings", formatValue(t.incomplete_buildings)],
      ["tiles", "tiles", formatValue(t.tiles)],
      ["unreadable tiles", "tiles_unreadable", formatValue(t.tiles_unreadable)],
    ]));

    panel.append(element("h3", { text: "Timings" }), definitionList([
      ["wall", "wall", formatSeconds(s.wall)],
      ["load", "load", formatSeconds(s.load)],
      ["split", "split", formatSeconds(s.split)],
      // Summed over the threads: may exceed the wall time.
      ["fuse (all threads)", "fuse", formatSeconds(s.fuse)],
      ["write", "write", formatSeconds(s.write)],
      ["components / s", "components_per_second", formatValue(s.components_per_second)],
      ["buildings / s", "buildings_per_second", formatValue(s.buildings_per_second)],
      ["threads", "threads", formatValue(s.threads)],
    ]));

    const warnings = [...(report.failed_tiles || []), ...(report.input_warnings || [])];
    if (warnings.length) {
      const list = element("ul", { class: "warnings" });
      for (const w of warnings) list.append(element("li", { text: typeof w === "string" ? w : JSON.stringify(w) }));
      panel.append(element("h3", { text: `Warnings (${warnings.length})` }), list);
    }

    panel.append(element("h3", { text: `Rejected and failed placements (${index.issues.length})` }));
    if (!index.issues.length) panel.append(element("p", { class: "hint", text: "None." }));
    else panel.append(issueList(index.issues));
  }

  // One item per placement that did not fuse; a click (or Enter) flies there.
  function issueList(records) {
    const list = element("ol", { id: "issues" });
    for (const record of records) {
      const item = element("li", {
        "data-placement": record.id, class: `issue status-${record.status}`,
        tabindex: "0", role: "button",
        title: record.position ? "Fly there" : "No position in the report",
      },
      element("span", { class: "pid", text: record.id }),
      element("span", { class: "badge", text: record.status }),
      element("span", { class: "building", text: record.building || "no building" }),
      element("span", { class: "reason", text: record.reason || "—" }));
      if (!record.position) item.classList.add("no-position");
      const go = () => flyToPlacement(record.id).catch((e) => setStatus(e.message, true));
      item.addEventListener("click", go);
      item.addEventListener("keydown", (event) => { if (event.key === "Enter") go(); });
      list.append(item);
    }
    return list;
  }

  // ---- flying to a placement --------------------------------------------------------

  // The camera for a placement: VIEW_DISTANCE_M out along its outward normal (facing,
  // east-north-up), looking back at it, up as close to the local vertical as it can be.
  function placementView(position) {
    const target = Cesium.Cartesian3.fromDegrees(position.lon, position.lat, position.height);
    const enu = Cesium.Transforms.eastNorthUpToFixedFrame(target);
    const [e, n, u] = position.facing || [0, 0, 1];
    const facing = Cesium.Matrix4.multiplyByPointAsVector(enu, new Cesium.Cartesian3(e, n, u), new Cesium.Cartesian3());
    Cesium.Cartesian3.normalize(facing, facing);
    const destination = Cesium.Cartesian3.add(
      target, Cesium.Cartesian3.multiplyByScalar(facing, VIEW_DISTANCE_M, new Cesium.Cartesian3()), new Cesium.Cartesian3());
    const direction = Cesium.Cartesian3.negate(facing, new Cesium.Cartesian3());
    // Up: the local vertical without its part along the view; north for a (near) horizontal
    // placement seen from above or below.
    const vertical = Cesium.Matrix4.multiplyByPointAsVector(enu, Cesium.Cartesian3.UNIT_Z, new Cesium.Cartesian3());
    const reference = Math.abs(Cesium.Cartesian3.dot(vertical, direction)) > 0.95
      ? Cesium.Matrix4.multiplyByPointAsVector(enu, Cesium.Cartesian3.UNIT_Y, new Cesium.Cartesian3())
      : vertical;
    const along = Cesium.Cartesian3.multiplyByScalar(direction, Cesium.Cartesian3.dot(reference, direction), new Cesium.Cartesian3());
    const up = Cesium.Cartesian3.normalize(Cesium.Cartesian3.subtract(reference, along, new Cesium.Cartesian3()), new Cesium.Cartesian3());
    return { target, destination, direction, up };
  }

  // A point on the placement's centre, drawn over everything (it may be inside a wall).
  // Only for placements that did not fuse: a fused one is there to be seen and picked.
  function markPlacement(record, target) {
    const { viewer } = state;
    if (state.marker) viewer.entities.remove(state.marker);
    state.marker = null;
    if (record.status === "fused") return;
    state.marker = viewer.entities.add({
      position: target,
      point: {
        pixelSize: 12, color: Cesium.Color.RED.withAlpha(0.85),
        outlineColor: Cesium.Color.WHITE, outlineWidth: 2,
        disableDepthTestDistance: Number.POSITIVE_INFINITY,
      },
      label: {
        text: record.id, font: "13px sans-serif", fillColor: Cesium.Color.WHITE,
        outlineColor: Cesium.Color.BLACK, outlineWidth: 3, style: Cesium.LabelStyle.FILL_AND_OUTLINE,
        pixelOffset: new Cesium.Cartesian2(0, -18), disableDepthTestDistance: Number.POSITIVE_INFINITY,
      },
    });
  }

  function markListItem(id) {
    for (const item of document.querySelectorAll("#issues li.current")) item.classList.remove("current");
    const item = document.querySelector(`#issues li[data-placement="${CSS.escape(id)}"]`);
    if (item) item.classList.add("current");
  }

  // Flies to a placement of the report; resolves once the flight has ended (or was
  // cancelled by another) and the tiles of the new view are loaded. state.flight is the
  // latest flight, for whoever wants to wait for the one a click started.
  function flyToPlacement(id) {
    state.flight = flyTo(id);
    return state.flight;
  }

  async function flyTo(id) {
    const record = state.index && state.index.placements.get(id);
    if (!record) throw new Error(`no placement ${id} in the report`);
    if (!record.position) throw new Error(`placement ${id} has no position in the report`);
    const view = placementView(record.position);
    markPlacement(record, view.target);
    markListItem(id);
    setStatus(`${id}: ${record.status}${record.reason ? ` (${record.reason})` : ""}`);
    await new Promise((resolve) => {
      state.viewer.camera.flyTo({
        destination: view.destination,
        orientation: { direction: view.direction, up: view.up },
        duration: FLIGHT_SECONDS,
        complete: resolve,
        cancel: resolve,
      });
    });
    await tilesSettled();
  }

  // ---- picking ----------------------------------------------------------------------

  // The building part under a canvas position; looks through the placement marker, which
  // is drawn on top of everything.
  function pickFeature(position) {
    const scene = state.viewer.scene;
    const isFeature = (picked) => picked instanceof Cesium.Cesium3DTileFeature;
    const first = scene.pick(position);
    if (isFeature(first) || !first) return isFeature(first) ? first : null;
    return scene.drillPick(position, 3).find(isFeature) || null;
  }

  function highlight(feature) {
    feature.color = HIGHLIGHT;
  }

  // A feature's colour without the highlight: the style's for it, or white (the texture
  // as it is). Evaluated now, not remembered: the texture toggle may have changed it.
  function naturalColor(feature) {
    const style = state.tileset.style;
    if (!style || !style.color) return Cesium.Color.WHITE;
    return style.color.evaluateColor(feature, new Cesium.Color());
  }

  function unhighlight() {
    if (state.picked) {
      try { state.picked.color = naturalColor(state.picked); } catch { /* its tile is gone */ }
    }
    state.picked = null;
  }

  function featureValue(feature, name) {
    const value = feature.getProperty(name);
    return value === undefined || value === null ? "" : String(value);
  }

  // What #feature shows for a part: its properties from the tile, then the report's
  // record of its placement (a component), its building (a surface) or its tile (the
  // remainder, whose building_id is the tile's name). Rows of [label, field, value].
  function describeFeature(feature) {
    const index = state.index || indexReport({});  // a click before the report is in
    const building = featureValue(feature, "building_id");
    const group = featureValue(feature, "component_id");
    const rows = [
      ["building", "building", building],
      ["class", "class", featureValue(feature, "semantic") || UNCLASSIFIED],
      ["component id", "component_id", group],
      ["library name", "component", featureValue(feature, "component")],
    ];
    const placement = index.fused.get(`${building}/${group}`);
    const buildingRecord = index.buildings.get(building);
    const tile = index.tiles.get(building);
    if (placement) {
      rows.push(
        ["placement", "placement", placement.id],
        ["status", "status", placement.status],
        ["reason", "reason", placement.reason],
        ["frames", "frames", placement.frames],
        ["texture", "texture", placement.texture],
        ["rim noise (m)", "rim_noise", placement.rim_noise],
        ["faces removed", "faces_removed", placement.faces_removed],
        ["faces added", "faces_added", placement.faces_added],
        ["alpha", "alpha", placement.alpha],
        ["fuse time (s)", "fuse_seconds", placement.seconds && placement.seconds.fuse]);
    } else if (buildingRecord) {
      rows.push(
        ["gamma", "gamma", buildingRecord.gamma],
        ["faces in", "faces_in", buildingRecord.faces_in],
        ["faces out", "faces_out", buildingRecord.faces_out],
        ["complete", "complete", buildingRecord.complete],
        ["placements", "placements", (buildingRecord.components || []).length],
        ["fuse time (s)", "fuse_seconds", buildingRecord.seconds && buildingRecord.seconds.fuse]);
    } else if (tile) {
      rows.push(
        ["remainder of tile", "tile", tile.tile],
        ["faces in", "faces_in", tile.faces_in],
        ["faces to buildings", "faces_to_buildings", tile.faces_to_buildings],
        ["faces to remainder", "faces_to_remainder", tile.faces_to_remainder]);
    }
    return rows;
  }

  function renderFeature(rows) {
    const panel = $("feature");
    panel.replaceChildren(element("h2", { id: "feature-title", text: "Picked part" }));
    if (!rows) {
      panel.append(element("p", { class: "hint", text: "Click a building part in the view." }));
      return;
    }
    panel.append(definitionList(rows.map(([label, field, value]) => [label, field, formatValue(value)])));
  }

  function showPick(feature) {
    unhighlight();
    if (!feature) {
      state.lastPick = null;
      renderFeature(null);
      return;
    }
    state.picked = feature;
    highlight(feature);
    const rows = describeFeature(feature);
    // lastPick: the raw values shown, by field (numbers stay numbers).
    state.lastPick = Object.fromEntries(rows.map(([, field, value]) => [field, value === undefined ? null : value]));
    renderFeature(rows);
  }

  function listenForClicks() {
    const handler = new Cesium.ScreenSpaceEventHandler(state.viewer.scene.canvas);
    handler.setInputAction((click) => showPick(pickFeature(click.position)),
                           Cesium.ScreenSpaceEventType.LEFT_CLICK);
    document.addEventListener("keydown", (event) => { if (event.key === "Escape") showPick(null); });
  }

  // ---- start ------------------------------------------------------------------------

  function listenToButtons() {
    $("texture-toggle").addEventListener("click", () => {
      state.photo = !state.photo;
      applyColouring();
    });
    $("home").addEventListener("click", () => zoomToDistrict());
  }

  async function start() {
    renderLegend();
    renderFeature(null);
    try {
      state.viewer = createViewer();
    } catch (e) {
      console.error("Cesium could not start (no WebGL?):", e);
      setStatus(`Cesium could not start (WebGL): ${e && e.message ? e.message : e}`, true);
      return;
    }
    listenToButtons();
    listenForClicks();

    // The report and the tileset load side by side; the page is useful without a report.
    const reportLoaded = loadReport().then((report) => {
      state.report = report;
      state.index = indexReport(report);
      renderReport(report, state.index);
    }).catch((e) => {
      state.index = indexReport({});
      console.warn(`no report: ${e.message}`);
      $("report").querySelector(".hint").textContent = `No report: ${e.message}`;
    });
    try {
      state.tileset = await loadTileset();
    } catch (e) {
      console.error("tileset.json could not be loaded:", e);
      setStatus(`tileset.json could not be loaded: ${e && e.message ? e.message : e}`, true);
      return;
    }
    applyColouring();
    await zoomToDistrict();
    await reportLoaded;
    try {
      await tilesSettled();
    } catch (e) {
      console.error(e.message);
      setStatus(e.message, true);
      return;
    }
    const t = (state.report && state.report.totals) || {};
    setStatus(state.report ? `${formatValue(t.buildings)} buildings, ${formatValue(t.fused)} of ` +
                             `${formatValue(t.placements)} placements fused.` : "Tileset loaded (no report).");
    window.viewerReady = true;
  }

  // For the end-to-end test and the console.
  window.viewerReady = false;
  window.semanticmeshViewer = {
    get viewer() { return state.viewer; },
    get tileset() { return state.tileset; },
    get report() { return state.report; },
    get lastPick() { return state.lastPick; },
    get photo() { return state.photo; },
    get flight() { return state.flight; },
    flyToPlacement,
    tilesSettled,
    // The page (CSS pixel) coordinates of a placement's centre, or null if off screen.
    placementScreenPoint(id) {
      const record = state.index && state.index.placements.get(id);
      if (!record || !record.position) return null;
      const { lon, lat, height } = record.position;
      const scene = state.viewer.scene;
      const point = Cesium.SceneTransforms.worldToWindowCoordinates(scene, Cesium.Cartesian3.fromDegrees(lon, lat, height));
      if (!point) return null;
      const rect = scene.canvas.getBoundingClientRect();
      return { x: rect.left + point.x, y: rect.top + point.y };
    },
    // The part at page (CSS pixel) coordinates, without picking it: { building, class,
    // component_id } or null. For the test, to tell an occluded window from a wrong pick.
    partAt(x, y) {
      const rect = state.viewer.scene.canvas.getBoundingClientRect();
      const feature = pickFeature(new Cesium.Cartesian2(x - rect.left, y - rect.top));
      if (!feature) return null;
      return { building: featureValue(feature, "building_id"), class: featureValue(feature, "semantic"),
               component_id: featureValue(feature, "component_id") };
    },
    // Distance (m) from the camera to a placement's centre.
    cameraDistanceTo(id) {
      const record = state.index && state.index.placements.get(id);
      if (!record || !record.position) return null;
      const { lon, lat, height } = record.position;
      return Cesium.Cartesian3.distance(state.viewer.camera.positionWC, Cesium.Cartesian3.fromDegrees(lon, lat, height));
    },
  };

  start();
})();
