// The HTML replay of closed-loop episodes (replay.hpp). The data goes into the page as one JSON
// object: lengths in integer centimetres and angles in milliradians (compact, exact to what a
// bird's-eye view shows), every world step kept; the page's script draws it on a canvas.
#include "seal/closedloop/replay.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "seal/geometry/box.hpp"
#include "seal/scenarios/spd.hpp"

namespace seal::closedloop {
namespace {
using nlohmann::json;
using seal::scenarios::AgentState;

long long cm(double metres) { return std::llround(metres * 100.0); }
long long mrad(double rad) { return std::llround(rad * 1000.0); }
json round3(double v) {  // figures for the header; JSON has no inf / NaN
  if (!std::isfinite(v)) return nullptr;
  return std::round(v * 1000.0) / 1000.0;
}

std::string hex(const std::array<std::uint8_t, 3>& rgb) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", rgb[0], rgb[1], rgb[2]);
  return buf;
}

// Ground polygons in drawing order, static boxes (buildings, poles) as footprints, the RSU pole.
json map_json(const seal::scenarios::WorldMap& map) {
  json ground = json::array(), boxes = json::array();
  for (const auto& g : map.ground) {
    json pts = json::array();
    for (const auto& p : g.pts) {
      pts.push_back(cm(p.x));
      pts.push_back(cm(p.y));
    }
    ground.push_back({{"c", hex(g.rgb)}, {"p", std::move(pts)}});
  }
  for (const auto& b : map.boxes)
    boxes.push_back(
        {cm(b.centre.x), cm(b.centre.y), cm(b.length), cm(b.width), mrad(b.yaw), hex(b.rgb)});
  return {{"ground", std::move(ground)},
          {"boxes", std::move(boxes)},
          {"rsu", {cm(map.infra_position[0]), cm(map.infra_position[1])}}};
}

// The ego's box centre (kEgoCentreOffset ahead of the rear axle) and heading per tick, flat.
json ego_track(const EpisodeResult& r) {
  json e = json::array();
  for (const TickRecord& k : r.ticks) {
    const auto& p = k.ego.pose;
    e.push_back(cm(p.x + seal::geometry::kEgoCentreOffset * std::cos(p.yaw)));
    e.push_back(cm(p.y + seal::geometry::kEgoCentreOffset * std::sin(p.yaw)));
    e.push_back(mrad(p.yaw));
  }
  return e;
}

// One letter per road user (the ego's included, index 0): which camera saw it at this planning
// tick. "n" neither, "v" the vehicle camera, "r" the RSU camera, "b" both.
// Empty without visibility (EpisodeOptions::visibility off).
std::string seen_code(const Sightings& s, std::size_t agents) {
  if (s.vehicle.empty() && s.rsu.empty()) return "";
  std::string code(agents, 'n');
  for (std::size_t i = 0; i < agents; ++i) {
    const bool v = i < s.vehicle.size() && s.vehicle[i];
    const bool r = i < s.rsu.size() && s.rsu[i];
    code[i] = v && r ? 'b' : v ? 'v' : r ? 'r' : 'n';
  }
  return code;
}

json metrics_json(const EpisodeMetrics* m) {
  if (m == nullptr) return nullptr;
  return {{"collided", m->collided},
          {"other", m->other_class},
          {"parked", m->other_parked},
          {"seen_by", m->seen_by},
          {"t_col", round3(m->collision_time)},
          {"progress", round3(m->progress)},
          {"ratio", round3(m->progress_ratio)},
          {"done", m->route_done},
          {"min_ttc", round3(m->min_ttc)},
          {"red", m->red_lights},
          {"score", round3(m->score)},
          {"layout", m->layout},
          {"intention", m->intention},
          {"hidden", m->hidden_hazard}};
}

// The collision point: midway between the ego's box centre and the other party's at the last
// tick (the step at which the boxes first overlapped). Null without a collision.
json collision_point(const EpisodeResult& r, const json& ego) {
  if (!r.collided || r.ticks.empty()) return nullptr;
  const std::size_t last = r.ticks.size() - 1;
  double x = ego[3 * last].get<double>() / 100.0, y = ego[3 * last + 1].get<double>() / 100.0;
  for (const AgentState& a : r.ticks.back().agents) {
    if (a.id != r.other_id) continue;
    x = (x + a.x) / 2;
    y = (y + a.y) / 2;
  }
  return {cm(x), cm(y)};
}

// An arm: the ego track, the other road users per tick (flat x, y, yaw; x null while inactive),
// the sightings and the plan of each planning tick, the collision point and the metrics.
json arm_json(int episode, const ReplayArm& arm) {
  if (arm.result == nullptr || arm.result->ticks.empty() || arm.result->ticks[0].agents.empty())
    throw std::invalid_argument("replay: episode " + std::to_string(episode) + " arm " + arm.arm +
                                " has no scene record (EpisodeOptions::record_scene)");
  const EpisodeResult& r = *arm.result;
  json info = json::array(), agents = json::array(), seen = json::array(), plans = json::array();
  const std::size_t n = r.ticks.empty() ? 0 : r.ticks.front().agents.size();
  for (std::size_t i = 1; i < n; ++i) {
    const AgentState& a = r.ticks.front().agents[i];
    info.push_back({seal::scenarios::dair_type_name(a.cls), cm(a.length), cm(a.width), a.parked});
  }
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    const TickRecord& tick = r.ticks[k];
    json row = json::array();
    for (std::size_t i = 1; i < n && i < tick.agents.size(); ++i) {
      const AgentState& a = tick.agents[i];
      row.push_back(a.active ? json(cm(a.x)) : json(nullptr));
      row.push_back(a.active ? cm(a.y) : 0);
      row.push_back(a.active ? mrad(a.yaw) : 0);
    }
    agents.push_back(std::move(row));
    seen.push_back(tick.planned ? json(seen_code(tick.seen, n)) : json(nullptr));
    if (tick.plan.empty()) continue;
    json pts = json::array();
    for (const auto& p : tick.plan) {
      pts.push_back(cm(p.x));
      pts.push_back(cm(p.y));
    }
    plans.push_back({{"k", k}, {"p", std::move(pts)}});
  }
  json ego = ego_track(r);
  json col = collision_point(r, ego);
  return {{"name", arm.arm},
          {"m", metrics_json(arm.metrics)},
          {"t0", r.ticks.empty() ? 0.0 : std::round(r.ticks.front().t * 100.0) / 100.0},
          {"ego", std::move(ego)},
          {"info", std::move(info)},
          {"agents", std::move(agents)},
          {"seen", std::move(seen)},
          {"plans", std::move(plans)},
          {"col", std::move(col)}};
}

// Page chrome: styles, controls, legend, the status element; the error handler sits in a script
// of its own so that a broken main script still reports.
constexpr const char* kHead = R"HTML(<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>seal replay</title>
<style>
body{font:13px sans-serif;margin:8px;background:#fafafa;color:#222}
#controls>*{margin-right:8px}#slider{width:420px;vertical-align:middle}
table{border-collapse:collapse;margin:6px 0}td,th{border:1px solid #ccc;padding:2px 8px}
tr.sel{background:#e3f2fd}canvas{border:1px solid #888;background:#2e3b2e}
#legend span{display:inline-block;margin-right:12px}
#legend i{display:inline-block;width:14px;height:10px;margin-right:4px;border:1px solid #333}
</style>
<script>window.onerror=function(m){document.getElementById('replay-status').textContent=
'error: '+m;};</script></head><body>
<h3 id="title"></h3><div id="episode-info"></div><table id="metrics"></table>
<div id="controls"><select id="episode"></select><select id="arm"></select>
<button id="play">play</button><input id="slider" type="range" min="0" max="0" value="0">
<span id="time"></span><label><input id="follow" type="checkbox" checked>follow ego</label>
<label><input id="trail" type="checkbox">all plans</label></div>
<canvas id="view" width="960" height="640"></canvas>
<div id="legend">
<span><i style="background:#43a047"></i>ego</span>
<span><i style="background:rgba(255,255,255,.35);border-style:dashed"></i>expert ego (ghost)</span>
<span><i style="background:#fb8c00"></i>seen by the RSU camera only</span>
<span><i style="background:#1e88e5"></i>by the vehicle camera only</span>
<span><i style="background:#8e24aa"></i>by both</span>
<span><i style="background:#616161"></i>by neither (latest planning tick)</span>
<span><i style="background:#bdbdbd"></i>no camera data</span>
<span><i style="border-style:dashed;border-color:#fff;background:#888"></i>parked</span>
<span><i style="background:#00e5ff"></i>plan (latest planning tick)</span>
<span><i style="background:#fdd835"></i>RSU pole</span>
<span><i style="background:#e53935"></i>collision</span>
</div><div>wheel: zoom; drag: pan (unticks follow)</div>
<div id="replay-status">loading</div>
)HTML";

// The viewer: parses the data, fills the controls, draws one frame per tick index.
constexpr const char* kScript = R"JS(<script>
(function(){
const D=JSON.parse(document.getElementById('replay-data').textContent);
document.title=D.title;document.getElementById('title').textContent=D.title;
const $=id=>document.getElementById(id),cv=$('view'),g=cv.getContext('2d');
const COL={n:'#616161',v:'#1e88e5',r:'#fb8c00',b:'#8e24aa'};
let ep=null,arm=null,k=0,timer=null,view={x:0,y:0,s:7},latest=[];
const fmt=(v,d)=>v===null||v===undefined?'-':Number(v).toFixed(d);
function sx(x){return (x/100-view.x)*view.s+cv.width/2;}
function sy(y){return cv.height/2-(y/100-view.y)*view.s;}
function box(x,y,yaw,l,w,fill,stroke,dash){
  const c=Math.cos(yaw/1000),s=Math.sin(yaw/1000),h=[[l,w],[-l,w],[-l,-w],[l,-w]];
  g.beginPath();h.forEach((p,i)=>{const px=x+(p[0]*c-p[1]*s)/2,py=y+(p[0]*s+p[1]*c)/2;
    i?g.lineTo(sx(px),sy(py)):g.moveTo(sx(px),sy(py));});g.closePath();
  g.setLineDash(dash||[]);if(fill){g.fillStyle=fill;g.fill();}
  if(stroke){g.strokeStyle=stroke;g.lineWidth=1.5;g.stroke();}g.setLineDash([]);
  g.beginPath();g.moveTo(sx(x),sy(y));g.lineTo(sx(x+l/2*c),sy(y+l/2*s));
  g.strokeStyle=stroke||'#000';g.lineWidth=1;g.stroke();}
function line(p,color,width){g.beginPath();for(let i=0;i<p.length;i+=2)
  i?g.lineTo(sx(p[i]),sy(p[i+1])):g.moveTo(sx(p[i]),sy(p[i+1]));
  g.strokeStyle=color;g.lineWidth=width;g.stroke();}
function drawMap(m){for(const q of m.ground){g.beginPath();for(let i=0;i<q.p.length;i+=2)
  i?g.lineTo(sx(q.p[i]),sy(q.p[i+1])):g.moveTo(sx(q.p[i]),sy(q.p[i+1]));
  g.closePath();g.fillStyle=q.c;g.fill();}
  g.globalAlpha=.6;for(const b of m.boxes)box(b[0],b[1],b[4],b[2],b[3],b[5],'#333');
  g.globalAlpha=1;}
function drawFrame(){
  const a=arm,n=a.ego.length/3;k=Math.min(k,Math.max(n-1,0));
  if($('follow').checked&&n>0){view.x=a.ego[3*k]/100;view.y=a.ego[3*k+1]/100;}
  g.fillStyle='#2e3b2e';g.fillRect(0,0,cv.width,cv.height);drawMap(ep.map);
  const rsu=ep.map.rsu;g.beginPath();g.arc(sx(rsu[0]),sy(rsu[1]),7,0,7);
  g.fillStyle='#fdd835';g.fill();g.strokeStyle='#000';g.stroke();
  const lp=latestPlan(a);for(const p of a.plans)if(p.k<=k&&(p===lp||$('trail').checked))
    line(p.p,p===lp?'#00e5ff':'rgba(0,229,255,.3)',p===lp?2.5:1);
  const seen=latest[k]===null?null:a.seen[latest[k]],row=a.agents[k]||[];
  a.info.forEach((inf,i)=>{if(row[3*i]===null||row[3*i]===undefined)return;
    const c=seen?COL[seen[i+1]]:'#bdbdbd';
    box(row[3*i],row[3*i+1],row[3*i+2],inf[1],inf[2],c,inf[3]?'#fff':'#000',inf[3]?[3,2]:null);});
  const gh=ep.ghost,gk=Math.round((a.t0-ep.ghost_t0)*10)+k;
  if(gh&&gk>=0&&3*gk<gh.length)
    box(gh[3*gk],gh[3*gk+1],gh[3*gk+2],D.ego_size[0],D.ego_size[1],'rgba(255,255,255,.35)','#fff',[4,3]);
  if(n>0)box(a.ego[3*k],a.ego[3*k+1],a.ego[3*k+2],D.ego_size[0],D.ego_size[1],'#43a047','#000');
  if(a.col){g.beginPath();g.arc(sx(a.col[0]),sy(a.col[1]),k===n-1?12:8,0,7);
    g.strokeStyle=k===n-1?'#e53935':'rgba(229,57,53,.5)';g.lineWidth=k===n-1?4:2;g.stroke();}
  $('slider').value=k;$('time').textContent='t = '+(a.t0+k/10).toFixed(1)+' s ('+(k+1)+'/'+n+')';}
function latestPlan(a){let best=null;for(const p of a.plans)if(p.k<=k)best=p;return best;}
function metricsTable(){
  let h='<tr><th>arm</th><th>collision</th><th>progress [m] (of expert)</th>'+
    '<th>min TTC [s]</th><th>score</th></tr>';
  ep.arms.forEach(a=>{const m=a.m||{};const c=m.collided?('yes: '+m.other+(m.parked?
    ' (parked)':'')+', seen by '+m.seen_by+', at '+fmt(m.t_col,1)+' s'):m.collided===false?'no':'-';
    h+='<tr'+(a===arm?' class="sel"':'')+'><td>'+a.name+'</td><td>'+c+'</td><td>'+
      fmt(m.progress,1)+' ('+fmt(m.ratio,2)+(m.done?', route done':'')+')</td><td>'+
      (m.min_ttc===null?'\u221e':fmt(m.min_ttc,2))+'</td><td>'+fmt(m.score,3)+'</td></tr>';});
  const table=$('metrics');table.innerHTML=h;
  const m=(ep.arms[0]&&ep.arms[0].m)||{};
  $('episode-info').textContent='episode '+ep.episode+(m.layout?': '+m.layout+', '+
    m.intention+(m.hidden?', hidden hazard':''):'');}
function selectArm(i){arm=ep.arms[i];$('arm').value=i;latest=[];let last=null;
  arm.seen.forEach((s,j)=>{if(s!==null)last=j;latest.push(last);});
  $('slider').max=Math.max(arm.ego.length/3-1,0);metricsTable();drawFrame();}
function selectEpisode(i){ep=D.episodes[i];$('episode').value=i;const s=$('arm');s.innerHTML='';
  ep.arms.forEach((a,j)=>s.add(new Option(a.name,j)));k=0;if(ep.arms.length)selectArm(0);}
function stop(){if(timer)clearInterval(timer);timer=null;$('play').textContent='play';}
$('play').onclick=()=>{if(timer)return stop();if(k>=arm.ego.length/3-1)k=0;
  $('play').textContent='pause';timer=setInterval(()=>{if(k>=arm.ego.length/3-1)return stop();
    k++;drawFrame();},100);};
$('slider').oninput=e=>{k=+e.target.value;drawFrame();};
$('episode').onchange=e=>{stop();selectEpisode(+e.target.value);};
$('arm').onchange=e=>{selectArm(+e.target.value);};
$('follow').onchange=$('trail').onchange=()=>drawFrame();
cv.onwheel=e=>{e.preventDefault();view.s*=e.deltaY<0?1.2:1/1.2;drawFrame();};
let drag=null;cv.onmousedown=e=>{drag=[e.clientX,e.clientY];};window.onmouseup=()=>{drag=null;};
cv.onmousemove=e=>{if(!drag)return;$('follow').checked=false;view.x-=(e.clientX-drag[0])/view.s;
  view.y+=(e.clientY-drag[1])/view.s;drag=[e.clientX,e.clientY];drawFrame();};
D.episodes.forEach((e,i)=>$('episode').add(new Option('episode '+e.episode,i)));
// #selftest: draw every frame of every arm (all plans shown), for headless checks.
let frames='';if(location.hash==='#selftest'){let f=0;$('trail').checked=true;
  D.episodes.forEach((e,i)=>{selectEpisode(i);e.arms.forEach((a,j)=>{selectArm(j);
    for(k=0;k<a.ego.length/3;k++){drawFrame();f++;}});});frames=', '+f+' frames drawn';}
if(D.episodes.length)selectEpisode(0);
$('replay-status').textContent='ok '+D.episodes.length+' episodes'+frames;
})();
</script></body></html>
)JS";

// Escapes text for an HTML element.
std::string html_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string replay_html(const std::string& title, const std::vector<ReplayEpisode>& episodes) {
  json eps = json::array();
  for (const ReplayEpisode& e : episodes) {
    json arms = json::array();
    if (e.map == nullptr)
      throw std::invalid_argument("replay: episode " + std::to_string(e.episode) + " has no map");
    for (const ReplayArm& a : e.arms) arms.push_back(arm_json(e.episode, a));
    const bool ghost = e.expert != nullptr && !e.expert->ticks.empty();
    eps.push_back(
        {{"episode", e.episode},
         {"map", map_json(*e.map)},
         {"arms", std::move(arms)},
         {"ghost", ghost ? ego_track(*e.expert) : json(nullptr)},
         {"ghost_t0", ghost ? std::round(e.expert->ticks.front().t * 100.0) / 100.0 : 0.0}});
  }
  // '<' only occurs inside JSON strings, where \u003c is the same character: the data can then
  // never close its script element.
  std::string data;
  const json page = {{"title", title},
                     {"ego_size", {cm(seal::geometry::kEgoLength), cm(seal::geometry::kEgoWidth)}},
                     {"episodes", std::move(eps)}};
  for (char c : page.dump()) data += c == '<' ? std::string("\\u003c") : std::string(1, c);
  std::string head = kHead;
  const std::string placeholder = "<title>seal replay</title>";
  head.replace(head.find(placeholder), placeholder.size(),
               "<title>" + html_text(title) + "</title>");
  return head + "<script id=\"replay-data\" type=\"application/json\">" + data + "</script>\n" +
         kScript;
}

}  // namespace seal::closedloop
