// The page's style sheet, injected by main.js: one file to embed, no separate CSS asset.
export const CSS = `
* { box-sizing: border-box; }
html, body { margin: 0; height: 100%; background: #10141c; color: #d8dee9; font: 13px/1.35 system-ui, sans-serif; }
#app { display: grid; grid-template-columns: 320px 1fr; grid-template-rows: 1fr auto; height: 100vh; }
#side { grid-row: 1 / 3; overflow: hidden; display: flex; flex-direction: column; border-right: 1px solid #2b3342; background: #141a24; }
#side header { padding: 8px 10px; border-bottom: 1px solid #2b3342; }
#side h1 { font-size: 14px; margin: 0 0 6px; }
#side select, #bar select { background: #1d2533; color: inherit; border: 1px solid #3a4558; border-radius: 3px; padding: 2px 4px; max-width: 100%; }
#info { padding: 6px 10px; border-bottom: 1px solid #2b3342; white-space: pre-wrap; }
.note { color: #ebcb8b; }
.err { color: #bf616a; font-weight: 600; }
#filters { padding: 6px 10px; display: flex; flex-wrap: wrap; gap: 4px; border-bottom: 1px solid #2b3342; }
#filters button, #bar button { background: #1d2533; color: inherit; border: 1px solid #3a4558; border-radius: 3px; padding: 2px 7px; cursor: pointer; }
#filters button.on { background: #3b4a66; border-color: #88c0d0; }
#toggles { padding: 4px 10px; display: flex; flex-wrap: wrap; gap: 8px; border-bottom: 1px solid #2b3342; }
#list { overflow-y: auto; flex: 1; }
#list table { width: 100%; border-collapse: collapse; }
#list th, #list td { padding: 2px 6px; text-align: right; white-space: nowrap; }
#list th { position: sticky; top: 0; background: #141a24; color: #8fa1b3; font-weight: 500; }
#list td:nth-child(2) { text-align: left; }
#list tr.sel td { background: #2e3a50; }
#list tbody tr { cursor: pointer; }
#list tbody tr:hover td { background: #222c3c; }
.o0 { color: #a3be8c; } .o1 { color: #bf616a; } .o2 { color: #ebcb8b; }
#view { position: relative; overflow: hidden; }
#view canvas { display: block; }
#hud { position: absolute; top: 8px; left: 10px; background: rgba(16,20,28,0.75); padding: 6px 9px; border-radius: 4px; white-space: pre; font: 12px/1.4 ui-monospace, monospace; pointer-events: none; }
#legend { position: absolute; bottom: 8px; right: 10px; background: rgba(16,20,28,0.75); padding: 6px 9px; border-radius: 4px; pointer-events: none; }
.sw { display: inline-block; width: 10px; height: 10px; margin: 0 4px 0 8px; vertical-align: middle; }
#bar { display: flex; align-items: center; gap: 6px; padding: 6px 10px; border-top: 1px solid #2b3342; background: #141a24; }
#bar input[type=range] { flex: 1; }
#steplabel { min-width: 150px; text-align: right; font-family: ui-monospace, monospace; }
#curves { position: absolute; inset: 0; display: none; background: #10141c; }
`;
