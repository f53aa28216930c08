// The pages' own script: draws every plot (a div.vl holding its Vega-Lite
// spec) with vega-embed, sorts a table.sortable by the clicked column, and
// drives a report's time slider. Vega, Vega-Lite and vega-embed are inlined
// before it.
(function () {
  'use strict';

  // Plots with a time cursor (a cursor_t parameter), and the slider's time.
  var cursorViews = [];
  var cursorTime = null;

  function setCursor(view) {
    view.signal('cursor_t', cursorTime).runAsync().catch(function (error) { console.error(error); });
  }

  function drawPlots() {
    var pending = [];
    document.querySelectorAll('div.vl').forEach(function (div) {
      var spec = JSON.parse(div.querySelector('script[type="application/json"]').textContent);
      var target = document.createElement('div');
      div.appendChild(target);
      var embedded = vegaEmbed(target, spec, {actions: false, renderer: div.dataset.renderer || 'svg'});
      if ((spec.params || []).some(function (p) { return p.name === 'cursor_t'; })) {
        embedded = embedded.then(function (result) {
          cursorViews.push(result.view);
          setCursor(result.view);
          return result;
        });
      }
      pending.push(embedded);
    });
    // The browser test waits for this mark before it looks at the plots.
    Promise.all(pending).then(
        function () { document.body.dataset.plots = 'drawn'; },
        function (error) { console.error(error); });
  }

  // A cell's sort key: its data-sort attribute, else its text; numbers sort
  // as numbers. Rows without a key (a failed session) stay last.
  function sortKey(row, column) {
    var cell = row.cells[column];
    if (!cell || cell.colSpan > 1) return null;
    var text = cell.dataset.sort !== undefined ? cell.dataset.sort : cell.textContent.trim();
    var number = parseFloat(text);
    return isNaN(number) ? text.toLowerCase() : number;
  }

  function makeSortable(table) {
    var headers = table.tHead ? table.tHead.rows[0].cells : [];
    Array.prototype.forEach.call(headers, function (header, column) {
      header.addEventListener('click', function () {
        var ascending = header.dataset.order !== 'ascending';
        Array.prototype.forEach.call(headers, function (h) { delete h.dataset.order; });
        header.dataset.order = ascending ? 'ascending' : 'descending';
        var body = table.tBodies[0];
        var rows = Array.prototype.slice.call(body.rows);
        rows.sort(function (a, b) {
          var x = sortKey(a, column), y = sortKey(b, column);
          if (x === null || y === null) return (x === null) - (y === null);
          var order = x < y ? -1 : x > y ? 1 : 0;
          return ascending ? order : -order;
        });
        rows.forEach(function (row) { body.appendChild(row); });
      });
    });
  }

  // The slider shows frame i: the video frame with its drawings, the
  // simulated arm at the same video time, and that time on the plots over it.
  function setUpSlider(scrub) {
    var frames = JSON.parse(scrub.querySelector('script[type="application/json"]').textContent);
    var slider = scrub.querySelector('input[type="range"]');
    var image = scrub.querySelector('img');
    var simulated = scrub.querySelector('.sim');
    var label = scrub.querySelector('.when');
    function show(i) {
      var frame = frames[i];
      image.src = 'data:image/jpeg;base64,' + frame.jpeg;
      simulated.innerHTML = frame.sim;
      label.textContent = 'video t = ' + frame.t.toFixed(3) + ' s, simulation t = ' + frame.sim_t.toFixed(3) + ' s';
      scrub.dataset.frame = String(i);
      cursorTime = frame.t;
      cursorViews.forEach(setCursor);
    }
    slider.max = String(frames.length - 1);
    slider.addEventListener('input', function () { show(parseInt(slider.value, 10)); });
    show(0);
  }

  document.addEventListener('DOMContentLoaded', function () {
    document.querySelectorAll('table.sortable').forEach(makeSortable);
    document.querySelectorAll('.scrub').forEach(setUpSlider);
    drawPlots();
  });
})();
