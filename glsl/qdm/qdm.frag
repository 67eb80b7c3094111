#version 110
// =====================================================================================
// Quadtree displacement mapping - fragment shader
//
// Thesis: Medic 2009, Sec. 6.4 (optimising the search for the intersection), carried
//         forward beyond the thesis. Sec. 6.4.1's cone maps skip empty space with a
//         bake per field; a maximum mipmap skips it by hierarchy, from a chain built
//         in milliseconds, in O(log N) steps.
// Paper:  M. Drobot, "Quadtree Displacement Mapping with Height Blending", GPU Pro
//         (W. Engel, ed.), 2010. The hierarchy is Tevs, Ihrke, Seidel's (I3D 2008).
//
// The map (the `max_mip` baker, src/assets/bakers/max_mip.rs): a node of level k covers
// 2^k x 2^k cells (a cell is the square between four texel centres, where GL_LINEAR
// interpolates bilinearly); its least depth m is the highest point of the relief there.
// A node's texel holds its four children's m (R, G, B, A), so one read serves the ray
// while it crosses them, and the last two texels read are held: a node's m costs a read
// only where the ray enters a parent it has not just read. A cell's m is the least of
// its four corners, which its own texel holds: one read gives the bound and the patch;
// neighbouring cells share corners, so a cell entered from the last one takes their
// common edge from it and reads the texel a cell further on: along a row of cells one
// read serves two.
// Per fragment:
//   1. the view ray from depth 0, in cell units (x = u*W - 1/2, y = v*H - 1/2);
//   2. from a node about as wide as (a share of) the ray's run; at each node the ray is
//      at depth t:
//      - above the node's least depth m: nothing in the node is reached before depth m,
//        so step to depth m if the ray gets there inside the node (and look closer: two
//        levels down, one from level 2), else to where it leaves the node (and look
//        wider: one level up where it leaves the parent too, else at the sibling);
//      - at or below m: two levels down (one from level 2), without moving;
//   3. at level 0 the cell is a box at its highest corner (Drobot's texel box); where the
//      ray enters it and where it leaves the cell, the depth follows from the cell's four
//      corners, read from the cell's texel. Inside the relief at the entry: the hit; at
//      the exit: `refine_steps` halvings of a binary search between the two on the
//      bilinear height map (Drobot's refinement), then one secant step between the last
//      bracket's ends find the crossing; else the walk goes on. Inside one cell the
//      bilinear height map is the patch of the four corners already read, so the
//      halvings evaluate it from them and read nothing more.
//      (Maximum mipmaps, glsl/max_mip/, solve the patch exactly instead.)
// Self-shadowing (Sec. 6.1.3 as in relief mapping) walks the light's ray the same way,
// up from the hit toward the light (going up, a ray is deepest where it enters a node:
// above the node's m there, it passes over the whole node). It only asks whether the
// relief blocks the light, which on a rough field it mostly does near the hit, where the
// view ray's texels are still held. Depth correction as in relief mapping. Node steps
// are reported to the probe as RELIEFLAB_CONE (a step over empty space by precomputed
// bounds, as the cones do).
// =====================================================================================

// ---- Output mode (the harness defines one; ARCHITECTURE.md, "Output modes") -------------
// none defined: colour; RELIEFLAB_OUTPUT_HIT: (u, v, depth of the hit, height-map
// fetches); RELIEFLAB_OUTPUT_STEPS: (fetches, 0, 0, 1); RELIEFLAB_OUTPUT_NORMAL:
// the shading normal N' at the hit, packed N'/2 + 1/2; RELIEFLAB_OUTPUT_SHADOW:
// the light reaching the hit (1 lit, 0 shadowed).

// ---- The probe (relieflab inspect; src/render/output.rs, "The probe") ---------------------
#ifndef RELIEFLAB_PROBE
#define RELIEFLAB_PROBE(kind, uv, ray_depth, map_depth)
#endif

uniform sampler2D color_map;   // material colour
uniform sampler2D normal_map;  // RGB = packed tangent-space normal, A = depth (Sec. 5.1)
uniform sampler2D max_mip;     // the atlas of the max_mip baker, GL_NEAREST

uniform vec4 ambient;     // i_a: ambient light colour (times k_a = the texel colour)
uniform vec4 diffuse;     // i_d: diffuse light colour (times k_d = the texel colour)
uniform vec4 specular;    // k_s*i_s: colour of the highlight
uniform float shininess;  // alpha: Phong exponent

uniform float depth_scale;     // relief depth in texture units (eq. 4.1.1)
uniform int max_steps;         // node visits at most, per ray
uniform int refine_steps;      // halvings of the binary search in the cell the ray enters
uniform bool self_shadow;      // trace toward the light from the hit (Sec. 6.1.3)
uniform bool depth_correction; // write the hit's depth to gl_FragDepth
uniform bool clip_tile;        // discard rays whose hit leaves the [0,1]^2 tile

uniform mat4 world_view_projection;  // to project the hit point (depth correction)

varying vec2 tex_coord;
varying vec3 light_ts;
varying vec3 view_ts;
varying vec3 position_os;
varying vec3 view_os;

const int MAX_STEPS = 512;   // the manifest's ranges stop here
const int MAX_REFINE = 16;
// Additions to Tevs et al.'s walk, measured in fetches per pixel at 80 deg on fields it
// was not tuned on (`relieflab bench scale --material`; README, "The tracers as the field
// grows"): the view ray starts at the level whose nodes are an eighth of its run across
// the texture (the light's ray, from the hit, at a sixteenth of its run), and the walk
// goes down two levels at a time - any node holding the ray bounds it, so the child's
// read, which the grandchild's tightens, is saved where the ray goes on down - but one
// from level 2, whose texel holds the level-1 bounds that the climb back from the cells
// reads anyway; texels read are held (above). Fewer reads, the same hits.
const float VIEW_START = 0.125;
const float LIGHT_START = 0.0625;
const float DOWN = 2.0;
const float MIN_COS = 0.05;  // as relief mapping: a floor on V.z keeps the ray finite

// The level to look at below `level`: DOWN levels down, but one from level 2.
float down_from(float level)
{
    return max(level - (level <= 2.0 ? 1.0 : DOWN), 0.0);
}

float fetches = 0.0;  // map reads made, for the hit and steps outputs
float bracket = 0.0;  // the depth span the last refinement left (the hit lies in it)

// Texels held between reads, for the view's ray and then the light's, which starts where
// the view's ended. Above the cells, the last two read (their level and node): the parent
// of the node the ray is in, and the one before - most often the parent's parent, which
// the ray climbs back to when it leaves the parent (Tevs et al. read a node per step).
vec4 held = vec4(1.0);
vec3 held_at = vec3(-1.0);
vec4 prev = vec4(1.0);
vec3 prev_at = vec3(-1.0);
// At the bottom, the last cell walked (its corner depths) and the last cell texel read,
// which may be of a cell ahead of it, with the cells they are of (cell units, not
// wrapped).
vec4 last_cell = vec4(1.0);
vec2 last_cell_at = vec2(-1e9);
vec4 last_read = vec4(1.0);
vec2 last_read_at = vec2(-1e9);

// The atlas's layout (src/assets/bakers/max_mip.rs), read from its top row in main().
vec2 cells;       // W, H: the height field's size, cells per tile
vec2 atlas;       // AW, AH: the atlas's size in texels
float ph;         // the power of two >= H
float log_ph;     // log2(ph)
float top;        // K: the level whose one node is the whole tile

float power_of_two_at_least(float n)
{
    float p = 1.0;
    for (int i = 0; i < 17; i++) {
        if (p >= n) break;
        p *= 2.0;
    }
    return p;
}

void read_layout()
{
    vec4 meta = floor(texture2D(max_mip, vec2(0.0, 0.99999)) * 255.0 + 0.5);
    cells = vec2(meta.r * 256.0 + meta.g, meta.b * 256.0 + meta.a);
    float pw = power_of_two_at_least(cells.x);
    ph = power_of_two_at_least(cells.y);
    float p = max(pw, ph);
    top = 0.0;
    for (int i = 0; i < 17; i++) {
        if (exp2(top) >= p) break;
        top += 1.0;
    }
    log_ph = 0.0;
    for (int i = 0; i < 17; i++) {
        if (exp2(log_ph) >= ph) break;
        log_ph += 1.0;
    }
    // Y_{K+1}: the rows the levels above 0 take.
    float rows = ph - max(ph / exp2(top), 1.0) + max(top - log_ph, 0.0);
    atlas = vec2(cells.x + max(pw * 0.5, 1.0), max(cells.y, rows) + 1.0);
}

// The texel of node `node` (within the tile) of `level`: level 0 gives the cell's corner
// depths (t00, t10, t01, t11), a higher level the least depths of its four children
// (nodes 2n, 2n + (1, 0), 2n + (0, 1), 2n + (1, 1) of the level below, as R, G, B, A).
// Counted, and reported to the probe at the ray's point x (cell units), depth t.
vec4 node_at(float level, vec2 node, vec2 x, float t, bool shadow)
{
    fetches += 1.0;
    vec2 texel = node;
    if (level > 0.0) {
        texel += vec2(cells.x, ph - max(ph / exp2(level - 1.0), 1.0) + max(level - 1.0 - log_ph, 0.0));
    }
    vec4 v = texture2D(max_mip, (texel + 0.5) / atlas);
    RELIEFLAB_PROBE(shadow ? RELIEFLAB_SHADOW : RELIEFLAB_CONE, (x + 0.5) / cells, t,
                    min(min(v.r, v.g), min(v.b, v.a)));
    return v;
}

// The corner depths (t00, t10, t01, t11) of `cell` (cell units, not wrapped) for the
// walk at the bottom. Neighbouring cells share an edge's two corners: a cell entered from
// the last one walked takes that edge from it and reads the texel one cell further on,
// which holds the cell's far edge and, where the ray goes on straight, all of the next
// cell - along a row of cells one read serves two. Reads counted and reported as node_at.
vec4 cell_corners(vec2 cell, vec2 x, float t, bool shadow)
{
    if (cell == last_read_at) {
        last_cell = last_read;
        last_cell_at = cell;
        return last_read;
    }
    if (cell == last_cell_at) return last_cell;  // the light's ray from the view's hit
    vec2 step = cell - last_cell_at;
    bool edge = abs(step.x) + abs(step.y) == 1.0;
    vec2 q = edge ? cell + step : cell;
    vec2 tile = floor(q / cells) * cells;
    vec4 read = node_at(0.0, q - tile, x, t, shadow);
    vec4 c = read;
    if (edge) {
        vec4 near = last_cell;
        c = step.x > 0.5 ? vec4(near.g, read.r, near.a, read.b)
          : (step.x < -0.5 ? vec4(read.g, near.r, read.a, near.b)
          : (step.y > 0.5 ? vec4(near.b, near.a, read.r, read.g)
          : vec4(read.b, read.a, near.r, near.g)));
    }
    last_read = read;
    last_read_at = q;
    last_cell = c;
    last_cell_at = cell;
    return c;
}

// The patch's depth at x (cell units) from the cell's corners (t00, t10, t01, t11) with
// its origin at `corner`: the bilinear interpolation GL_LINEAR does, without a read.
float patch_depth(vec4 c, vec2 corner, vec2 x)
{
    vec2 f = clamp(x - corner, 0.0, 1.0);
    return mix(mix(c.r, c.g, f.x), mix(c.b, c.a, f.x), f.y);
}

// Drobot's refinement in one cell: the ray from depth t0 (where it reaches the cell's
// box) to t1 (where it leaves the cell); the first depth found inside the relief, or -1.
// Whether the ray is inside at either end, and at each halving, comes from the corners
// the node read brought: the bilinear height map that the chapter's refinement samples is,
// inside the cell, their patch (what GL_LINEAR returns, but for its 8-bit rounding).
float refine(vec4 c, vec2 corner, vec2 origin, vec2 slope, float t0, float t1, bool shadow)
{
    bracket = 0.0;
    // f = ray depth - relief depth: < 0 above the relief, >= 0 inside.
    float f_out = t0 - patch_depth(c, corner, origin + slope * t0);
    if (f_out >= 0.0) return t0;
    float f_in = t1 - patch_depth(c, corner, origin + slope * t1);
    if (f_in < 0.0) return -1.0;  // still above where it leaves the cell
    // The light's ray only asks whether it is blocked: it crosses the relief in this cell,
    // after t0 (the caller compares t0 with the hit; no halvings needed).
    if (shadow) return t0;
    float outside = t0;
    float inside = t1;
    for (int i = 0; i < MAX_REFINE; i++) {
        if (i >= refine_steps) break;
        float middle = 0.5 * (outside + inside);
        float h = patch_depth(c, corner, origin + slope * middle);
        if (middle >= h) {
            inside = middle;
            f_in = middle - h;
        } else {
            outside = middle;
            f_out = middle - h;
        }
    }
    bracket = inside - outside;
    // The last bracket's ends, joined by a straight line (a secant step, as POM's): where
    // it crosses the relief.
    return outside + bracket * (-f_out) / max(f_in - f_out, 1e-6);
}

// The level to look at after leaving a node of `level` from `cell` to the point `next`:
// one level up where the step left the parent node too (nothing is known of the new
// parent), the same level where it stays in the parent (whose least depth the ray has
// already passed: the sibling is the next bound worth reading). Tevs et al., Sec. 4.1.
float up(float level, vec2 cell, vec2 next, float top)
{
    float parent = exp2(level + 1.0);
    vec2 before = floor(cell / parent);
    vec2 after = floor(floor(next) / parent);
    return (before == after) ? level : min(level + 1.0, top);
}

// Walks the hierarchy along the ray from `start` (depth 0) going `down` per unit of depth,
// from depth t_from to t_end. Down (dir 1, t_end > t_from): returns the first depth
// where it meets the relief, or t_end if it meets nothing before. Up (dir -1, t_end <
// t_from: the light's ray from the hit): returns a depth where it meets the relief, or -1
// if it meets none. `shadow`: the light's ray (probe kind SHADOW).
float trace(vec2 start, vec2 down, float t_from, float t_end, float dir, bool shadow)
{
    vec2 origin = start * cells - 0.5;
    vec2 slope = down * cells;
    vec2 ahead = dir * vec2(slope.x > 0.0 ? 1.0 : (slope.x < 0.0 ? -1.0 : 0.0),
                      slope.y > 0.0 ? 1.0 : (slope.y < 0.0 ? -1.0 : 0.0));
    // Start at the smallest level whose nodes are as wide as a share of the ray's run
    // across the texture (VIEW_START, LIGHT_START): the levels above would each cost a
    // read and step little farther.
    float run = max(abs(slope.x), abs(slope.y)) * abs(t_end - t_from) + 1.0;
    float share = run * (shadow ? LIGHT_START : VIEW_START);
    float level = top;
    for (int i = 0; i < 17; i++) {
        if (level <= 0.0 || exp2(level - 1.0) < share) break;
        level -= 1.0;
    }
    float t = t_from;
    for (int i = 0; i < MAX_STEPS; i++) {
        if (i >= max_steps || dir * (t - t_end) >= 0.0) break;
        float size = exp2(level);
        vec2 x = origin + slope * t;
        // The cell the ray is entering (a thousandth of a cell ahead), and its node.
        vec2 cell = floor(x + ahead * 1e-3);
        vec2 tile = floor(cell / cells) * cells;
        vec2 node = floor((cell - tile) / size);
        vec2 lo = tile + node * size;
        vec2 hi = tile + min((node + 1.0) * size, cells);
        // The node's least depth m. A cell's is the least of its corners, read from its
        // own texel: the patch needs them anyway, so one read serves both (its parent's
        // texel, read first, would save the corners' read only where the bound is not
        // reached - seldom where the ray walks the cells). A higher node's m is a channel
        // of its parent's texel, read unless it is held (the top node, which has no
        // parent, from its own; a 1-texel field's top node is its one cell: its corners).
        vec4 corners;
        float m;
        if (level == 0.0 && top > 0.0) {
            corners = cell_corners(cell, x, t, shadow);
            m = min(min(corners.r, corners.g), min(corners.b, corners.a));
        } else {
            vec2 parent = level < top ? floor(node * 0.5) : node;
            vec3 want = vec3(min(level + 1.0, top), parent);
            if (held_at != want) {
                vec4 kids = prev_at == want ? prev : node_at(want.x, parent, x, t, shadow);
                prev = held;
                prev_at = held_at;
                held = kids;
                held_at = want;
            }
            corners = held;
            if (level >= top) {
                m = min(min(held.r, held.g), min(held.b, held.a));
            } else {
                vec2 k = node - 2.0 * parent;
                m = k.y < 0.5 ? (k.x < 0.5 ? held.r : held.g) : (k.x < 0.5 ? held.b : held.a);
            }
        }
        // Where the ray leaves the node.
        vec2 far = vec2(ahead.x > 0.0 ? hi.x : lo.x, ahead.y > 0.0 ? hi.y : lo.y);
        vec2 exits = vec2(slope.x != 0.0 ? (far.x - origin.x) / slope.x : dir * 1e9,
                          slope.y != 0.0 ? (far.y - origin.y) / slope.y : dir * 1e9);
        float t_exit = dir > 0.0 ? max(min(exits.x, exits.y), t) : min(max(exits.x, exits.y), t);
        if (level == 0.0) {
            if (dir > 0.0) {
                float from = max(t, m);  // nothing in the cell is shallower than m
                if (from <= t_exit) {
                    float hit = refine(corners, lo, origin, slope, from, min(t_exit, t_end), shadow);
                    if (hit >= 0.0) return hit;
                }
            } else if (m <= t) {
                float hit = refine(corners, lo, origin, slope, max(t_exit, t_end), t, shadow);
                if (hit >= 0.0) return hit;
            }
            t = t_exit;
            level = up(level, cell, origin + slope * t + ahead * 1e-3, top);
        } else if (m <= t) {
            level = down_from(level);
        } else if (dir > 0.0 && m < t_exit) {
            t = m;
            level = down_from(level);
        } else {
            t = t_exit;
            level = up(level, cell, origin + slope * t + ahead * 1e-3, top);
        }
    }
    return dir > 0.0 ? min(t, t_end) : -1.0;
}

// ---- Shading: Phong, eq. 4.2.1.5, the same in every technique -------------------------
vec3 shade(vec2 uv, float lit)
{
    vec3 n = normalize(texture2D(normal_map, uv).rgb * 2.0 - 1.0);
    vec3 l = normalize(light_ts);
    vec3 v = normalize(view_ts);
    vec3 r = reflect(-l, n);
    vec3 albedo = texture2D(color_map, uv).rgb;
    float n_dot_l = max(dot(n, l), 0.0);
    float r_dot_v = max(dot(r, v), 0.0);
    // Additions, as in relief mapping: the light fades below the geometric horizon, and
    // no highlight where the light is behind the perturbed surface.
    float horizon = clamp(4.0 * l.z, 0.0, 1.0) * lit;
    return ambient.rgb * albedo
         + horizon * diffuse.rgb * albedo * n_dot_l
         + horizon * specular.rgb * pow(r_dot_v, shininess) * step(0.0, n_dot_l - 1e-4);
}

void main()
{
    // Derivatives first, in uniform control flow (depth correction, as relief mapping).
    vec3 dp_dx = dFdx(position_os);
    vec3 dp_dy = dFdy(position_os);
    vec2 dt_dx = dFdx(tex_coord);
    vec2 dt_dy = dFdy(tex_coord);
    float texture_area = abs(dt_dx.x * dt_dy.y - dt_dx.y * dt_dy.x);
    float object_per_texture = sqrt(length(cross(dp_dx, dp_dy)) / max(texture_area, 1e-20));

    read_layout();

    // ---- The view ray: depth 0 at the fragment's coordinate, down to depth 1 ----------
    vec3 v = normalize(view_ts);
    float cos_view = max(v.z, MIN_COS);
    vec2 down_view = -v.xy / cos_view * depth_scale;  // texture units per unit of depth
    // Depth 1 is the deepest the relief goes: the ray is inside it there at the latest.
    float hit = trace(tex_coord, down_view, 0.0, 1.0, 1.0, false);
    vec2 uv = tex_coord + down_view * hit;

    if (clip_tile && (uv.x < 0.0 || uv.x > 1.0 || uv.y < 0.0 || uv.y > 1.0)) {
        discard;
    }

    // ---- Self-shadowing, Sec. 6.1.3: the light's ray from the hit up to depth 0 ----------
    float lit = 1.0;
    if (self_shadow) {
        vec3 l = normalize(light_ts);
        vec2 down_light = -l.xy / max(l.z, MIN_COS) * depth_scale;
        vec2 entry = uv - down_light * hit;
        // Blocked if it meets the relief clearly above the hit. (Addition: a margin of two
        // depth steps of the 8-bit map and the refinement's last bracket keeps a point
        // from shadowing itself; a hair more, so that a ray starting level with a plateau
        // - at whole steps - is not blocked by it either way it is walked.)
        float margin = 2.0 / 255.0 + bracket + 1e-6;
        if (hit > margin && trace(entry, down_light, hit - margin, 0.0, -1.0, true) >= 0.0) {
            lit = 0.0;
        }
    }

    // ---- Depth correction (Policarpo, Oliveira, Comba, I3D 2005), as relief mapping ------
    if (depth_correction) {
        float behind = hit * depth_scale * object_per_texture / cos_view;
        vec3 p = position_os - normalize(view_os) * behind;
        vec4 clip = world_view_projection * vec4(p, 1.0);
        gl_FragDepth = 0.5 * (gl_DepthRange.diff * clip.z / clip.w + gl_DepthRange.near + gl_DepthRange.far);
    } else {
        gl_FragDepth = gl_FragCoord.z;
    }

#if defined(RELIEFLAB_OUTPUT_HIT)
    gl_FragColor = vec4(uv, hit, fetches);
#elif defined(RELIEFLAB_OUTPUT_STEPS)
    gl_FragColor = vec4(fetches, 0.0, 0.0, 1.0);
#elif defined(RELIEFLAB_OUTPUT_NORMAL)
    gl_FragColor = vec4(normalize(texture2D(normal_map, uv).rgb * 2.0 - 1.0) * 0.5 + 0.5, 1.0);
#elif defined(RELIEFLAB_OUTPUT_SHADOW)
    gl_FragColor = vec4(vec3(lit), 1.0);
#else
    gl_FragColor = vec4(shade(uv, lit), 1.0);
#endif
}
