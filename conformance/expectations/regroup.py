#!/usr/bin/env python3
"""Turn a raw `vitrail conform --write-expectations RAW` list into the body of piglit.txt.

Usage: regroup.py RAW [PIGLIT_DIR] > body.txt
The rules below hold the diagnosed cause of each group of failures (checked by hand against the
tests); compiler tests the front end wrongly accepts are described from their own comments or
from MANUAL; anything no rule covers is marked "not diagnosed" with the failure message.
"""
import re, sys, os
PIGLIT = sys.argv[2] if len(sys.argv) > 2 else '../shared/conformance/piglit'
raw = open(sys.argv[1]).read().splitlines()

NO_ATTR0 = ("gl/glsl: no attribute at location 0 — user attributes start at 16, so a program without "
            "gl_Vertex drawing [vertex data] arrays draws nothing (GL 2.1 §2.8); Mesa gives the first "
            "user attribute location 0")
RULES = [
    (r'/interpolation/|vbo-generic-float|really-big-triangle', None, NO_ATTR0),
    (r'or-operator-short-circuit', None,
     "glsl/naga: the side effect of `||`'s right operand (++x) happens though the left is true (GLSL 1.10 §5.9 short-circuit)"),
    (r'glsl-fs-lots-of-tex', None,
     "gl: GL_RGBA textures keep float texels, 0.01 is not stored as 3/255 like 8-bit drivers (FORMAT.md §3.2): 34 lookups sum to 0.34, not 0.40"),
    (r'glsl-fs-shadow2D-clamp-z', None,
     "glsl link: a vertex varying and a fragment uniform both named `texcoords` are treated as one uniform with mismatched types (Mesa links it)"),
    (r'gl_Position-not-written-check', None,
     "glsl link: accepts a vertex shader that never writes gl_Position (Mesa: link error in GLSL 1.10)"),
    (r'global-const-intializer-mismatch|global-initializer-(un)?matched-expression', None,
     "glsl link: accepts a global with initializers in several units that Mesa rejects (only identical constant initializers may be repeated)"),
    (r'varying-read-but-not-written', None,
     "glsl link: accepts a varying the fragment stage reads and the vertex stage declares but never writes (Mesa link error)"),
    (r'link-struct-usage', None,
     "glsl link: a global struct declared in two vertex units is not one shared variable (func() in unit 2 writes a separate copy)"),
    (r'override-builtin', r'probe at', "glsl: a built-in overridden in another unit or after the call is used where the built-in must be (GLSL 1.10 §6.1: a redefinition is only visible after its prototype, within the units linked with it)"),
    (None, r'do not meet the required', "glsl: implicitly sized global arrays (`vec2 a[];`, GLSL 1.10 §4.1.9: size from the largest constant index) reach naga unsized (global variable invalid)"),
    (r'glsl-fs-ivec4-mat3', None, "glsl: ivec4(mat3) constructor (GLSL 1.10 §5.4.2 matrix → vector, with float → int) rejected by naga: `Unable to cast`"),
    (r'glsl-mat-110', None, "glsl: `mat4x2` as an identifier (not a keyword before GLSL 1.20) lexed as a type name"),
    (None, r"doesn't relate to a valid destination for a store", "glsl: assignment to an indexed swizzle / swizzle of a swizzle (`v.zyx[i] =`) not lowered (naga: not a valid store destination)"),
    (None, r'Expression returns void', "glsl: `?:` with void operands as an expression statement (allowed in GLSL 1.10) rejected by naga"),
    (r'vs-mat2-array-assignment', None, "glsl: component of a matrix column as an l-value (`a[0].x = 0.0`) not lowered (naga: Can't lookup field)"),
    (None, r'matCx2', "glsl: mat2 in a uniform struct: naga cannot lay out matCx2 in std140 (wgpu issue 4375)"),
    (None, r'function call order not supported', "glsl: internal compiler error `function call order not supported` (a function called before its definition)"),
    (None, r'Prototype already defined', "glsl: `Prototype already defined` for a user function overriding a built-in (GLSL 1.10 §8 allows it)"),
    (None, r'Unknown type: sampler2D', "glsl: sampler2D as a struct member is not supported (naga: `Unknown type: sampler2D`)"),
    (None, r'index out of bounds', "glsl: internal compiler error during validation (index out of bounds)"),
]

def comment_text(path):
    text = open(os.path.join(PIGLIT, path), errors='replace').read()
    out = []
    for l in text.splitlines():
        s = l.strip()
        if not (s.startswith('//') or s.startswith('/*') or s.startswith('*')):
            if out: break
            continue
        s = re.sub(r'^(//|/\*+|\*+/?)', '', s).strip().rstrip('*/').strip()
        if not s or re.match(r'\[(end )?config\]|expect_result|glsl_version|check_link|require_extensions', s):
            continue
        out.append(s)
    t = ' '.join(out)
    t = re.sub(r'^FAIL\s*[-:]?\s*', '', t)
    return t[:160]

MANUAL = {
 'scoping-02.frag': "a declaration as the body of if/else opens a scope; `g` is then undeclared (GLSL 1.10 §6.1/§4.1)",
 'tex_rect-02.frag': "sampler2DRect with GL_ARB_texture_rectangle disabled",
 'unsized-array-non-const-index.vert': "gl_TexCoord (unsized) indexed with a non-constant before a size is declared (GLSL 1.10 §4.1.9)",
 'ParseTest3.frag': "const initialised from built-in calls / a non-constant (GLSL 1.10 §4.3.2: const needs constant expressions)",
 'array1.frag': "two-dimensional array",
 'attribute2.vert': "attribute array (GLSL 1.10 §4.3.3)",
 'conditional2.frag': "?: with int and float operands (no implicit conversion in 1.10)",
 'constFunc.frag': "const initialised from a user function call",
 'constructor3.V110.frag': "vec4 constructor with too many components (GLSL 1.10 §5.4.2)",
 'dataType13.frag': "float * int (no implicit conversion in 1.10)",
 'dataType2.frag': "uniform initialiser (GLSL 1.10 has none)",
 'function5.frag': "non-void function without a return statement",
 'function8.frag': "const inout parameter",
 'identifier2.frag': "identifier starting with gl_ (GLSL 1.10 §3.6 reserved)",
 'main3.vert': "main returning int",
 'matrix.V110.frag': "matrix constructed from a matrix (GLSL 1.20 feature)",
 'varying3.frag': "varying with an initialiser",
 'gl_TexCoord-as-global.frag': "gl_TexCoord redeclared as a plain global",
 'gl_TexCoord-as-global.vert': "gl_TexCoord redeclared as a plain global",
 'gl_TexCoord-as-uniform.vert': "gl_TexCoord redeclared as a uniform",
 'gl_TexCoord-as-varying-vec3.frag': "gl_TexCoord redeclared with type vec3",
 'gl_TexCoord-as-varying-vec3.vert': "gl_TexCoord redeclared with type vec3",
 'void-unary_plus.vert': "unary + applied to a void call",
}

for line in raw:
    path, rest = line.split(',', 1)
    status, msg = rest.split(' # ', 1) if ' # ' in rest else (rest, '')
    msg = re.sub(r' \(bytes.*', '', msg)
    reason = None
    for prule, mrule, r in RULES:
        if (prule is None or re.search(prule, path)) and (mrule is None or re.search(mrule, msg)):
            reason = r; break
    if reason is None:
        if msg.startswith('compile succeeded but expect_result is fail'):
            base = path.rsplit('/',1)[1]
            reason = "glsl strict: accepts what the test must reject: " + (MANUAL.get(base) or comment_text(path))
        elif msg.startswith('compile failed but expect_result is pass'):
            e = re.sub(r'^.*?error: ', '', msg)
            reason = "glsl: rejects valid GLSL 1.10: " + e
        elif 'failed to compile' in msg:
            e = re.sub(r'^.*?error: ', '', msg)
            reason = "glsl: valid shader rejected: " + e
        else:
            reason = "not diagnosed: " + msg
    reason = reason.replace('#', 'no.')[:240]
    print(f"{path},{status} # {reason}")
