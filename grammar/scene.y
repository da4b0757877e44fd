// The scene language (docs/scene-language.md): Bison grammar, C++ skeleton.
// Every statement starts with a keyword, so a block body is a list of statements in any
// order and error recovery is natural: on a syntax error the parser drops tokens until
// the next keyword of the block (rule `error` in every body). Values go straight into
// the SceneDesc held by SceneParseContext; what a block requires and which keywords
// apply to which shape is checked when the block closes (SceneParseContext::endBlock),
// value ranges afterwards by validateScene. Generated at build time, never committed.
%skeleton "lalr1.cc"
%require "3.8"
%define api.namespace {tomato::grammar}
%define api.parser.class {SceneParser}
%define api.token.constructor
%define api.value.type variant
%define api.token.prefix {TOK_}
%define api.location.type {tomato::grammar::Span}
%define parse.assert
%define parse.error custom
%locations
// Sphere and nozzle emitters take a `radius`, and so does the fluid (its smoothing
// radius): after an emitter, `radius` belongs to the emitter (shift), as documented.
%expect 2

%param {void* yyscanner} {tomato::grammar::SceneParseContext& ctx}

%code requires {
#include <string>
#include <utility>
#include <vector>

#include "core/types.h"
#include "scene/scene_parse_context.h"
}

%code provides {
namespace tomato::grammar {
// Keyword spelling -> token kind, or -1 when `word` is no keyword (a NAME).
int keywordToken(std::string_view word);
}
#define YY_DECL                                                                  \
    tomato::grammar::SceneParser::symbol_type tomato_scene_lex(                  \
        void* yyscanner, tomato::grammar::SceneParseContext& ctx)
YY_DECL;
}

%code {
#include <algorithm>
#include <unordered_map>

#include "scene/scene_writer.h"

#define yylex tomato_scene_lex
#define KEY(obj, kw, at) ctx.key((obj).where, kw, at)
#define S ctx.scene
#define C ctx.cloth()
#define F ctx.fluid()
#define FS ctx.fluid().settings
#define E ctx.emitter()
#define ES ctx.emitter().settings
#define O ctx.obstacle()
#define OUT ctx.output()
using tomato::Vec3;
}

%token END 0 "end of file"
%token <std::string> STRING "string"
%token <std::string> NAME "name"
%token <double> NUMBER "number"
%token LBRACE "{"
%token RBRACE "}"
%token <std::string> SCENE "scene"
%token <std::string> DURATION "duration"
%token <std::string> FPS "fps"
%token <std::string> GRAVITY "gravity"
%token <std::string> CLOTH "cloth"
%token <std::string> FLUID "fluid"
%token <std::string> OBSTACLE "obstacle"
%token <std::string> CAMERA "camera"
%token <std::string> LIGHT "light"
%token <std::string> OUTPUT "output"
%token <std::string> GRID "grid"
%token <std::string> SIZE "size"
%token <std::string> CENTER "center"
%token <std::string> MESH "mesh"
%token <std::string> SCALE "scale"
%token <std::string> TRANSLATE "translate"
%token <std::string> MASS "mass"
%token <std::string> STRETCH "stretch"
%token <std::string> SHEAR "shear"
%token <std::string> BEND "bend"
%token <std::string> DAMPING "damping"
%token <std::string> AIR_FRICTION "air_friction"
%token <std::string> THICKNESS "thickness"
%token <std::string> WIND "wind"
%token <std::string> PIN "pin"
%token <std::string> INTEGRATOR "integrator"
%token <std::string> DT "dt"
%token <std::string> FILTER "filter"
%token <std::string> CONSISTENT "consistent"
%token <std::string> THESIS "thesis"
%token <std::string> SOLVER "solver"
%token <std::string> TOL "tol"
%token <std::string> MAX_ITER "max_iter"
%token <std::string> ON_INSTABILITY "on_instability"
%token <std::string> BLOCK "block"
%token <std::string> SPHERE "sphere"
%token <std::string> NOZZLE "nozzle"
%token <std::string> MIN "min"
%token <std::string> MAX "max"
%token <std::string> SPACING "spacing"
%token <std::string> VELOCITY "velocity"
%token <std::string> AT "at"
%token <std::string> DIRECTION "direction"
%token <std::string> RADIUS "radius"
%token <std::string> SPEED "speed"
%token <std::string> FROM "from"
%token <std::string> TO "to"
%token <std::string> REST_DENSITY "rest_density"
%token <std::string> STIFFNESS "stiffness"
%token <std::string> VISCOSITY "viscosity"
%token <std::string> SURFACE_TENSION "surface_tension"
%token <std::string> CFL "cfl"
%token <std::string> XSPH "xsph"
%token <std::string> NEAR_STIFFNESS "near_stiffness"
%token <std::string> MIN_DT "min_dt"
%token <std::string> WALL_FRICTION "wall_friction"
%token <std::string> DENSITY_TOLERANCE "density_tolerance"
%token <std::string> DIVERGENCE_TOLERANCE "divergence_tolerance"
%token <std::string> MAX_DENSITY_TOLERANCE "max_density_tolerance"
%token <std::string> MAX_ITERATIONS "max_iterations"
%token <std::string> REORDER_INTERVAL "reorder_interval"
%token <std::string> BOX "box"
%token <std::string> INSIDE "inside"
%token <std::string> PLANE "plane"
%token <std::string> POINT "point"
%token <std::string> NORMAL "normal"
%token <std::string> MAPS "maps"
%token <std::string> HEIGHT_MAP "height_map"
%token <std::string> FRICTION "friction"
%token <std::string> EYE "eye"
%token <std::string> TARGET "target"
%token <std::string> UP "up"
%token <std::string> FOV "fov"
%token <std::string> POSITION "position"
%token <std::string> INTENSITY "intensity"
%token <std::string> COLOR "color"
%token <std::string> OBJ "obj"
%token <std::string> PLY "ply"
%token <std::string> PNG "png"
%token <std::string> RIB "rib"
%token <std::string> PARTICLES "particles"
%token <std::string> TEXTURE "texture"
%token <std::string> SURFACE "surface"
%token <std::string> RESOLUTION "resolution"
%token <std::string> VISIBILITY "visibility"
%token <std::string> FIELD "field"

%type <double> num
%type <int> int
%type <tomato::Vec3> vec3
%type <std::string> word kw filter_form
%type <std::vector<int>> pins

%%

file: items ;
items: %empty | items top_item ;
top_item:
    scene_head scene_body "}"   { ctx.endBlock(); }
  | unknown
  | error
  ;
scene_head:
    "scene" STRING "{"          { ctx.beginScene($2, @2); }
  | "scene" NAME "{"            { ctx.quoteNameError($2, @2); ctx.beginScene($2, @2); }
  | "scene" "{"                 { ctx.missingNameError("scene", @2); ctx.beginScene("", @1); }
  ;

scene_body: %empty | scene_body scene_stmt ;
scene_stmt:
    "duration" num              { if (KEY(S, "duration", @1)) S.duration = $2; }
  | "fps" num                   { if (KEY(S, "fps", @1)) S.fps = $2; }
  | "gravity" vec3              { if (KEY(S, "gravity", @1)) S.gravity = $2; }
  | cloth_head cloth_body "}"       { ctx.endBlock(); }
  | fluid_head fluid_body "}"       { ctx.endBlock(); }
  | obstacle_head obstacle_body "}" { ctx.endBlock(); }
  | camera_head camera_body "}"     { ctx.endBlock(); }
  | light_head light_body "}"       { ctx.endBlock(); }
  | output_head output_body "}"     { ctx.endBlock(); }
  | unknown
  | error
  ;

cloth_head:
    "cloth" STRING "{"          { ctx.beginCloth($2, @2); }
  | "cloth" NAME "{"            { ctx.quoteNameError($2, @2); ctx.beginCloth($2, @2); }
  | "cloth" "{"                 { ctx.missingNameError("cloth", @2); ctx.beginCloth("", @1); }
  ;
fluid_head:
    "fluid" STRING "{"          { ctx.beginFluid($2, @2); }
  | "fluid" NAME "{"            { ctx.quoteNameError($2, @2); ctx.beginFluid($2, @2); }
  | "fluid" "{"                 { ctx.missingNameError("fluid", @2); ctx.beginFluid("", @1); }
  ;
obstacle_head:
    "obstacle" STRING "{"       { ctx.beginObstacle($2, @2); }
  | "obstacle" NAME "{"         { ctx.quoteNameError($2, @2); ctx.beginObstacle($2, @2); }
  | "obstacle" "{"              { ctx.missingNameError("obstacle", @2); ctx.beginObstacle("", @1); }
  ;
camera_head: "camera" "{"       { ctx.beginCamera(@1); } ;
light_head:  "light" "{"        { ctx.beginLight(@1); } ;
output_head: "output" "{"       { ctx.beginOutput(@1); } ;

// ---- cloth ------------------------------------------------------------------------
cloth_body: %empty | cloth_body cloth_stmt ;
cloth_stmt:
    "grid" int int              { if (KEY(C, "grid", @1)) { C.shape = tomato::ClothShape::Grid; C.grid_nx = $2; C.grid_ny = $3; } }
  | "size" num num              { if (KEY(C, "size", @1)) { C.size_x = $2; C.size_y = $3; } }
  | "center" vec3               { if (KEY(C, "center", @1)) C.center = $2; }
  | "mesh" STRING               { if (KEY(C, "mesh", @1)) { C.shape = tomato::ClothShape::Mesh; C.mesh = $2; } }
  | "texture" STRING            { if (KEY(C, "texture", @1)) C.texture = $2; }
  | "scale" num                 { if (KEY(C, "scale", @1)) C.scale = $2; }
  | "translate" vec3            { if (KEY(C, "translate", @1)) C.translate = $2; }
  | "mass" num                  { if (KEY(C, "mass", @1)) C.material.mass = $2; }
  | "stretch" num               { if (KEY(C, "stretch", @1)) C.material.stretch = $2; }
  | "shear" num                 { if (KEY(C, "shear", @1)) C.material.shear = $2; }
  | "bend" num                  { if (KEY(C, "bend", @1)) C.material.bend = $2; }
  | "damping" word              { if (KEY(C, "damping", @1)) ctx.setDamping($2, @2); }
  | "damping" word num          { if (KEY(C, "damping", @1)) { ctx.setDamping($2, @2); C.material.damping = $3; } }
  | "damping" num               { if (KEY(C, "damping", @1)) C.material.damping = $2; }
  | "air_friction" num          { if (KEY(C, "air_friction", @1)) C.material.air_friction = $2; }
  | "wind" vec3                 { if (KEY(C, "wind", @1)) C.material.wind = $2; }
  | "friction" num              { if (KEY(C, "friction", @1)) { C.static_friction = $2; C.dynamic_friction = $2; } }
  | "friction" num num          { if (KEY(C, "friction", @1)) { C.static_friction = $2; C.dynamic_friction = $3; } }
  | "thickness" num             { if (KEY(C, "thickness", @1)) C.thickness = $2; }
  | "pin" word                  { if (KEY(C, "pin", @1)) ctx.setPinWord($2, @2); }
  | "pin" pins                  { if (KEY(C, "pin", @1)) { C.pin_mode = tomato::PinMode::Indices; C.pins = std::move($2); } }
  | "integrator" word           { if (KEY(C, "integrator", @1)) ctx.setIntegrator($2, @2); }
  | "dt" num                    { if (KEY(C, "dt", @1)) C.integrator.dt = $2; }
  | "filter" num                { if (KEY(C, "filter", @1)) C.integrator.filter = $2; }
  | "filter" num filter_form    { if (KEY(C, "filter", @1)) { C.integrator.filter = $2; ctx.setFilterForm($3, @3); } }
  | "solver" word               { if (KEY(C, "solver", @1)) ctx.setClothSolver($2, @2); }
  | "tol" num                   { if (KEY(C, "tol", @1)) C.integrator.cg_tolerance = $2; }
  | "max_iter" int              { if (KEY(C, "max_iter", @1)) C.integrator.cg_max_iterations = $2; }
  | "on_instability" word       { if (KEY(C, "on_instability", @1)) ctx.setOnInstability($2, @2); }
  | unknown
  | error
  ;
// The forms are tokens, not NAMEs: after `filter L` a NAME may start the next
// (unknown) statement.
filter_form: "consistent" { $$ = std::move($1); } | "thesis" { $$ = std::move($1); } ;
pins:
    int                         { $$.push_back($1); }
  | pins int                    { $$ = std::move($1); $$.push_back($2); }
  ;

// ---- fluid ------------------------------------------------------------------------
fluid_body: %empty | fluid_body fluid_stmt ;
fluid_stmt:
    block_head block_opts
  | sphere_head sphere_opts
  | nozzle_head nozzle_opts
  | "solver" word               { if (KEY(F, "solver", @1)) ctx.setFluidSolver($2, @2); }
  | "rest_density" num          { if (KEY(F, "rest_density", @1)) FS.rest_density = $2; }
  | "stiffness" num             { if (KEY(F, "stiffness", @1)) FS.stiffness = $2; }
  | "near_stiffness" num        { if (KEY(F, "near_stiffness", @1)) FS.near_stiffness = $2; }
  | "viscosity" num             { if (KEY(F, "viscosity", @1)) FS.viscosity = $2; }
  | "surface_tension" num       { if (KEY(F, "surface_tension", @1)) FS.surface_tension = $2; }
  | "radius" num                { if (KEY(F, "radius", @1)) FS.radius = $2; }
  | "dt" num                    { if (KEY(F, "dt", @1)) FS.dt = $2; }
  | "cfl" num                   { if (KEY(F, "cfl", @1)) FS.cfl = $2; }
  | "min_dt" num                { if (KEY(F, "min_dt", @1)) FS.min_dt = $2; }
  | "xsph" num                  { if (KEY(F, "xsph", @1)) FS.xsph = $2; }
  | "wall_friction" num         { if (KEY(F, "wall_friction", @1)) FS.wall_friction = $2; }
  | "density_tolerance" num     { if (KEY(F, "density_tolerance", @1)) FS.density_tolerance = $2; }
  | "divergence_tolerance" num  { if (KEY(F, "divergence_tolerance", @1)) FS.divergence_tolerance = $2; }
  | "max_density_tolerance" num { if (KEY(F, "max_density_tolerance", @1)) FS.max_density_tolerance = $2; }
  | "max_iterations" int        { if (KEY(F, "max_iterations", @1)) FS.max_iterations = $2; }
  | "reorder_interval" int      { if (KEY(F, "reorder_interval", @1)) FS.reorder_interval = $2; }
  | unknown
  | error
  ;
block_head:  "block"            { ctx.beginEmitter(tomato::EmitterKind::Block, @1); } ;
sphere_head: "sphere"           { ctx.beginEmitter(tomato::EmitterKind::Sphere, @1); } ;
nozzle_head: "nozzle"           { ctx.beginEmitter(tomato::EmitterKind::Nozzle, @1); } ;
block_opts: %empty | block_opts block_opt ;
block_opt:
    "min" vec3                  { if (KEY(E, "min", @1)) ES.min = $2; }
  | "max" vec3                  { if (KEY(E, "max", @1)) ES.max = $2; }
  | spacing_opt
  | velocity_opt
  ;
sphere_opts: %empty | sphere_opts sphere_opt ;
sphere_opt:
    "center" vec3               { if (KEY(E, "center", @1)) ES.center = $2; }
  | radius_opt
  | spacing_opt
  | velocity_opt
  ;
nozzle_opts: %empty | nozzle_opts nozzle_opt ;
nozzle_opt:
    "at" vec3                   { if (KEY(E, "at", @1)) ES.center = $2; }
  | "direction" vec3            { if (KEY(E, "direction", @1)) ES.direction = $2; }
  | "speed" num                 { if (KEY(E, "speed", @1)) ES.speed = $2; }
  | "from" num                  { if (KEY(E, "from", @1)) ES.from = $2; }
  | "to" num                    { if (KEY(E, "to", @1)) ES.to = $2; }
  | radius_opt
  | spacing_opt
  ;
radius_opt:   "radius" num      { if (KEY(E, "radius", @1)) ES.radius = $2; } ;
spacing_opt:  "spacing" num     { if (KEY(E, "spacing", @1)) ES.spacing = $2; } ;
velocity_opt: "velocity" vec3   { if (KEY(E, "velocity", @1)) ES.velocity = $2; } ;

// ---- obstacle ---------------------------------------------------------------------
obstacle_body: %empty | obstacle_body obstacle_stmt ;
obstacle_stmt:
    "mesh" STRING               { if (KEY(O, "mesh", @1)) { O.shape = tomato::ObstacleShape::Mesh; O.mesh = $2; } }
  | "scale" num                 { if (KEY(O, "scale", @1)) O.scale = $2; }
  | "translate" vec3            { if (KEY(O, "translate", @1)) O.translate = $2; }
  | "box"                       { if (KEY(O, "box", @1)) O.shape = tomato::ObstacleShape::Box; }
  | "min" vec3                  { if (KEY(O, "min", @1)) O.min = $2; }
  | "max" vec3                  { if (KEY(O, "max", @1)) O.max = $2; }
  | "inside"                    { if (KEY(O, "inside", @1)) O.inside = true; }
  | "plane"                     { if (KEY(O, "plane", @1)) O.shape = tomato::ObstacleShape::Plane; }
  | "point" vec3                { if (KEY(O, "point", @1)) O.point = $2; }
  | "normal" vec3               { if (KEY(O, "normal", @1)) O.normal = $2; }
  | "sphere"                    { if (KEY(O, "sphere", @1)) O.shape = tomato::ObstacleShape::Sphere; }
  | "center" vec3               { if (KEY(O, "center", @1)) O.center = $2; }
  | "radius" num                { if (KEY(O, "radius", @1)) O.radius = $2; }
  | "maps" STRING               { if (KEY(O, "maps", @1)) O.friction_map = $2; }
  | "texture" STRING            { if (KEY(O, "texture", @1)) O.texture = $2; }
  | "height_map" STRING         { if (KEY(O, "height_map", @1)) O.height_map = $2; }
  | "friction" num              { if (KEY(O, "friction", @1)) { O.static_friction = $2; O.dynamic_friction = $2; } }
  | "friction" num num          { if (KEY(O, "friction", @1)) { O.static_friction = $2; O.dynamic_friction = $3; } }
  | unknown
  | error
  ;

// ---- camera, light, output --------------------------------------------------------
camera_body: %empty | camera_body camera_stmt ;
camera_stmt:
    "eye" vec3                  { if (KEY(ctx.camera(), "eye", @1)) ctx.camera().eye = $2; }
  | "target" vec3               { if (KEY(ctx.camera(), "target", @1)) ctx.camera().target = $2; }
  | "up" vec3                   { if (KEY(ctx.camera(), "up", @1)) ctx.camera().up = $2; }
  | "fov" num                   { if (KEY(ctx.camera(), "fov", @1)) ctx.camera().fov = $2; }
  | unknown
  | error
  ;
light_body: %empty | light_body light_stmt ;
light_stmt:
    "position" vec3             { if (KEY(ctx.light(), "position", @1)) ctx.light().position = $2; }
  | "intensity" num             { if (KEY(ctx.light(), "intensity", @1)) ctx.light().intensity = $2; }
  | "color" vec3                { if (KEY(ctx.light(), "color", @1)) ctx.light().color = $2; }
  | unknown
  | error
  ;
output_body: %empty | output_body output_stmt ;
output_stmt:
    "obj"                       { if (KEY(OUT, "obj", @1)) OUT.obj = true; }
  | "ply"                       { if (KEY(OUT, "ply", @1)) OUT.ply = true; }
  | "png"                       { if (KEY(OUT, "png", @1)) OUT.png = true; }
  | "png" int int               { if (KEY(OUT, "png", @1)) { OUT.png = true; OUT.png_width = $2; OUT.png_height = $3; } }
  | "rib"                       { if (KEY(OUT, "rib", @1)) OUT.rib = true; }
  | "surface"                   { if (KEY(OUT, "surface", @1)) OUT.surface = true; }
  | "resolution" num            { if (KEY(OUT, "resolution", @1)) OUT.surface_resolution = $2; }
  | "visibility" word           { if (KEY(OUT, "visibility", @1)) ctx.setVisibility($2, @2); }
  | "field" word                { if (KEY(OUT, "field", @1)) ctx.setSurfaceField($2, @2); }
  | "color" word                { if (KEY(OUT, "color", @1)) ctx.setClothColor($2, @2); }
  | "particles" word            { if (KEY(OUT, "particles", @1)) ctx.setParticleColor($2, @2); }
  | unknown
  | error
  ;

// ---- values -----------------------------------------------------------------------
num: NUMBER                     { $$ = $1; } ;
int: NUMBER                     { $$ = ctx.toInt($1, @1); } ;
vec3: num num num               { $$ = Vec3($1, $2, $3); } ;
word: NAME                      { $$ = std::move($1); } | kw { $$ = std::move($1); } ;

// A word that is no keyword where a statement is expected: one clear message (with the
// nearest keyword), its arguments and any braced body skipped.
unknown:
    NAME junk                   { ctx.unknownKeyword($1, @1); }
  | NAME junk "{" anything "}"  { ctx.unknownKeyword($1, @1); }
  ;
junk: %empty | junk NUMBER | junk STRING ;
anything: %empty | anything any_item ;
any_item: word | NUMBER | STRING | "{" anything "}" ;

kw:
    "scene" { $$ = std::move($1); }
  | "duration" { $$ = std::move($1); }
  | "fps" { $$ = std::move($1); }
  | "gravity" { $$ = std::move($1); }
  | "cloth" { $$ = std::move($1); }
  | "fluid" { $$ = std::move($1); }
  | "obstacle" { $$ = std::move($1); }
  | "camera" { $$ = std::move($1); }
  | "light" { $$ = std::move($1); }
  | "output" { $$ = std::move($1); }
  | "grid" { $$ = std::move($1); }
  | "size" { $$ = std::move($1); }
  | "center" { $$ = std::move($1); }
  | "mesh" { $$ = std::move($1); }
  | "scale" { $$ = std::move($1); }
  | "translate" { $$ = std::move($1); }
  | "mass" { $$ = std::move($1); }
  | "stretch" { $$ = std::move($1); }
  | "shear" { $$ = std::move($1); }
  | "bend" { $$ = std::move($1); }
  | "damping" { $$ = std::move($1); }
  | "air_friction" { $$ = std::move($1); }
  | "thickness" { $$ = std::move($1); }
  | "wind" { $$ = std::move($1); }
  | "pin" { $$ = std::move($1); }
  | "integrator" { $$ = std::move($1); }
  | "dt" { $$ = std::move($1); }
  | "filter" { $$ = std::move($1); }
  | "consistent" { $$ = std::move($1); }
  | "thesis" { $$ = std::move($1); }
  | "solver" { $$ = std::move($1); }
  | "tol" { $$ = std::move($1); }
  | "max_iter" { $$ = std::move($1); }
  | "on_instability" { $$ = std::move($1); }
  | "block" { $$ = std::move($1); }
  | "sphere" { $$ = std::move($1); }
  | "nozzle" { $$ = std::move($1); }
  | "min" { $$ = std::move($1); }
  | "max" { $$ = std::move($1); }
  | "spacing" { $$ = std::move($1); }
  | "velocity" { $$ = std::move($1); }
  | "at" { $$ = std::move($1); }
  | "direction" { $$ = std::move($1); }
  | "radius" { $$ = std::move($1); }
  | "speed" { $$ = std::move($1); }
  | "from" { $$ = std::move($1); }
  | "to" { $$ = std::move($1); }
  | "rest_density" { $$ = std::move($1); }
  | "stiffness" { $$ = std::move($1); }
  | "viscosity" { $$ = std::move($1); }
  | "surface_tension" { $$ = std::move($1); }
  | "cfl" { $$ = std::move($1); }
  | "xsph" { $$ = std::move($1); }
  | "near_stiffness" { $$ = std::move($1); }
  | "min_dt" { $$ = std::move($1); }
  | "wall_friction" { $$ = std::move($1); }
  | "density_tolerance" { $$ = std::move($1); }
  | "divergence_tolerance" { $$ = std::move($1); }
  | "max_density_tolerance" { $$ = std::move($1); }
  | "max_iterations" { $$ = std::move($1); }
  | "reorder_interval" { $$ = std::move($1); }
  | "box" { $$ = std::move($1); }
  | "inside" { $$ = std::move($1); }
  | "plane" { $$ = std::move($1); }
  | "point" { $$ = std::move($1); }
  | "normal" { $$ = std::move($1); }
  | "maps" { $$ = std::move($1); }
  | "height_map" { $$ = std::move($1); }
  | "friction" { $$ = std::move($1); }
  | "eye" { $$ = std::move($1); }
  | "target" { $$ = std::move($1); }
  | "up" { $$ = std::move($1); }
  | "fov" { $$ = std::move($1); }
  | "position" { $$ = std::move($1); }
  | "intensity" { $$ = std::move($1); }
  | "color" { $$ = std::move($1); }
  | "obj" { $$ = std::move($1); }
  | "ply" { $$ = std::move($1); }
  | "png" { $$ = std::move($1); }
  | "rib" { $$ = std::move($1); }
  | "particles" { $$ = std::move($1); }
  | "texture" { $$ = std::move($1); }
  | "surface" { $$ = std::move($1); }
  | "resolution" { $$ = std::move($1); }
  | "visibility" { $$ = std::move($1); }
  | "field" { $$ = std::move($1); }
  ;

%%

namespace tomato::grammar {

int keywordToken(std::string_view word) {
    static const std::unordered_map<std::string_view, int> table = {
        {"scene", SceneParser::token::TOK_SCENE},
        {"duration", SceneParser::token::TOK_DURATION},
        {"fps", SceneParser::token::TOK_FPS},
        {"gravity", SceneParser::token::TOK_GRAVITY},
        {"cloth", SceneParser::token::TOK_CLOTH},
        {"fluid", SceneParser::token::TOK_FLUID},
        {"obstacle", SceneParser::token::TOK_OBSTACLE},
        {"camera", SceneParser::token::TOK_CAMERA},
        {"light", SceneParser::token::TOK_LIGHT},
        {"output", SceneParser::token::TOK_OUTPUT},
        {"grid", SceneParser::token::TOK_GRID},
        {"size", SceneParser::token::TOK_SIZE},
        {"center", SceneParser::token::TOK_CENTER},
        {"mesh", SceneParser::token::TOK_MESH},
        {"scale", SceneParser::token::TOK_SCALE},
        {"translate", SceneParser::token::TOK_TRANSLATE},
        {"mass", SceneParser::token::TOK_MASS},
        {"stretch", SceneParser::token::TOK_STRETCH},
        {"shear", SceneParser::token::TOK_SHEAR},
        {"bend", SceneParser::token::TOK_BEND},
        {"damping", SceneParser::token::TOK_DAMPING},
        {"air_friction", SceneParser::token::TOK_AIR_FRICTION},
        {"thickness", SceneParser::token::TOK_THICKNESS},
        {"wind", SceneParser::token::TOK_WIND},
        {"pin", SceneParser::token::TOK_PIN},
        {"integrator", SceneParser::token::TOK_INTEGRATOR},
        {"dt", SceneParser::token::TOK_DT},
        {"filter", SceneParser::token::TOK_FILTER},
        {"consistent", SceneParser::token::TOK_CONSISTENT},
        {"thesis", SceneParser::token::TOK_THESIS},
        {"solver", SceneParser::token::TOK_SOLVER},
        {"tol", SceneParser::token::TOK_TOL},
        {"max_iter", SceneParser::token::TOK_MAX_ITER},
        {"on_instability", SceneParser::token::TOK_ON_INSTABILITY},
        {"block", SceneParser::token::TOK_BLOCK},
        {"sphere", SceneParser::token::TOK_SPHERE},
        {"nozzle", SceneParser::token::TOK_NOZZLE},
        {"min", SceneParser::token::TOK_MIN},
        {"max", SceneParser::token::TOK_MAX},
        {"spacing", SceneParser::token::TOK_SPACING},
        {"velocity", SceneParser::token::TOK_VELOCITY},
        {"at", SceneParser::token::TOK_AT},
        {"direction", SceneParser::token::TOK_DIRECTION},
        {"radius", SceneParser::token::TOK_RADIUS},
        {"speed", SceneParser::token::TOK_SPEED},
        {"from", SceneParser::token::TOK_FROM},
        {"to", SceneParser::token::TOK_TO},
        {"rest_density", SceneParser::token::TOK_REST_DENSITY},
        {"stiffness", SceneParser::token::TOK_STIFFNESS},
        {"viscosity", SceneParser::token::TOK_VISCOSITY},
        {"surface_tension", SceneParser::token::TOK_SURFACE_TENSION},
        {"cfl", SceneParser::token::TOK_CFL},
        {"xsph", SceneParser::token::TOK_XSPH},
        {"near_stiffness", SceneParser::token::TOK_NEAR_STIFFNESS},
        {"min_dt", SceneParser::token::TOK_MIN_DT},
        {"wall_friction", SceneParser::token::TOK_WALL_FRICTION},
        {"density_tolerance", SceneParser::token::TOK_DENSITY_TOLERANCE},
        {"divergence_tolerance", SceneParser::token::TOK_DIVERGENCE_TOLERANCE},
        {"max_density_tolerance", SceneParser::token::TOK_MAX_DENSITY_TOLERANCE},
        {"max_iterations", SceneParser::token::TOK_MAX_ITERATIONS},
        {"reorder_interval", SceneParser::token::TOK_REORDER_INTERVAL},
        {"box", SceneParser::token::TOK_BOX},
        {"inside", SceneParser::token::TOK_INSIDE},
        {"plane", SceneParser::token::TOK_PLANE},
        {"point", SceneParser::token::TOK_POINT},
        {"normal", SceneParser::token::TOK_NORMAL},
        {"maps", SceneParser::token::TOK_MAPS},
        {"height_map", SceneParser::token::TOK_HEIGHT_MAP},
        {"friction", SceneParser::token::TOK_FRICTION},
        {"eye", SceneParser::token::TOK_EYE},
        {"target", SceneParser::token::TOK_TARGET},
        {"up", SceneParser::token::TOK_UP},
        {"fov", SceneParser::token::TOK_FOV},
        {"position", SceneParser::token::TOK_POSITION},
        {"intensity", SceneParser::token::TOK_INTENSITY},
        {"color", SceneParser::token::TOK_COLOR},
        {"obj", SceneParser::token::TOK_OBJ},
        {"ply", SceneParser::token::TOK_PLY},
        {"png", SceneParser::token::TOK_PNG},
        {"rib", SceneParser::token::TOK_RIB},
        {"particles", SceneParser::token::TOK_PARTICLES},
        {"texture", SceneParser::token::TOK_TEXTURE},
        {"surface", SceneParser::token::TOK_SURFACE},
        {"resolution", SceneParser::token::TOK_RESOLUTION},
        {"visibility", SceneParser::token::TOK_VISIBILITY},
        {"field", SceneParser::token::TOK_FIELD}
    };
    auto it = table.find(word);
    return it == table.end() ? -1 : it->second;
}

namespace {
std::string describeExpected(SceneParser::symbol_kind_type k) {
    using K = SceneParser::symbol_kind;
    switch (k) {
        case K::S_NUMBER: return "a number";
        case K::S_STRING: return "a string in quotes";
        case K::S_NAME: return "a name";
        case K::S_YYEOF: return "end of file";
        default: break;
    }
    std::string n = SceneParser::symbol_name(k);
    if (n.size() >= 2 && n.front() == '"' && n.back() == '"') n = n.substr(1, n.size() - 2);
    return "'" + n + "'";
}

const char* blockWord(Block b) {
    switch (b) {
        case Block::Top: return "top-level";
        case Block::Scene: return "scene";
        case Block::Cloth: return "cloth";
        case Block::Fluid: return "fluid";
        case Block::Obstacle: return "obstacle";
        case Block::Camera: return "camera";
        case Block::Light: return "light";
        case Block::Output: return "output";
        case Block::Emitter: return "emitter";
    }
    return "";
}
}  // namespace

void SceneParser::report_syntax_error(const context& c) const {
    using K = symbol_kind;
    const auto& la = c.lookahead();
    std::string what;
    switch (c.token()) {
        case K::S_YYEOF: what = "end of file"; break;
        case K::S_NUMBER: what = "number " + formatReal(la.value.as<double>()); break;
        case K::S_STRING: what = "string " + quoteString(la.value.as<std::string>()); break;
        case K::S_NAME: what = "name '" + la.value.as<std::string>() + "'"; break;
        case K::S_LBRACE: what = "'{'"; break;
        case K::S_RBRACE: what = "'}'"; break;
        default: what = "keyword " + describeExpected(c.token()); break;
    }
    std::string msg = "unexpected " + what;

    symbol_kind_type expected[YYNTOKENS];
    const int n = c.expected_tokens(expected, YYNTOKENS);
    bool has_scene = false, has_visibility = false, has_rbrace = false, has_keywords = false;
    std::vector<std::string> names;
    for (int i = 0; i < n; ++i) {
        if (expected[i] == K::S_SCENE) has_scene = true;
        if (expected[i] == K::S_VISIBILITY) has_visibility = true;
        if (expected[i] == K::S_RBRACE) has_rbrace = true;
        if (expected[i] > K::S_RBRACE) has_keywords = true;
    }
    // Every keyword, from the top level's to the output block's: any word will do.
    const bool word_position = has_scene && has_visibility;
    if (word_position) {
        // After `integrator`, `solver`, `damping`, `pin`, `visibility`: any word.
        msg += ", expected a name";
    } else if (n > 7) {
        msg += std::string(", expected a ") + blockWord(ctx.block()) + " keyword";
        if (has_rbrace) msg += " or '}'";
    } else if (n > 0) {
        for (int i = 0; i < n; ++i) {
            // NAME is only there to catch unknown keywords: do not advertise it.
            if (expected[i] == K::S_NAME && has_keywords) continue;
            names.push_back(describeExpected(expected[i]));
        }
        msg += ", expected ";
        for (std::size_t i = 0; i < names.size(); ++i) {
            if (i > 0) msg += i + 1 == names.size() ? " or " : ", ";
            msg += names[i];
        }
    }
    if (c.token() == K::S_YYEOF && has_rbrace) msg += " to close " + ctx.openBlockDescription();
    ctx.syntaxError(c.location(), msg);
}

void SceneParser::error(const location_type& at, const std::string& message) {
    ctx.syntaxError(at, message);
}

}  // namespace tomato::grammar
