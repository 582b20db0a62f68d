// Texture lookups through Mesa (llvmpipe), EGL surfaceless, GL 4.5 compatibility context: one
// line per case of cases.txt (read on stdin), "case | r g b a" (four lanes for quad cases).
// Build: gcc -O1 -o ref ref.c -lEGL -lOpenGL; run: ./ref < cases.txt > llvmpipe-<version>.txt
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <GL/glext.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static GLenum en(const char *s) {
#define E(x) if (!strcmp(s, #x)) return GL_##x;
  E(NEAREST) E(LINEAR) E(NEAREST_MIPMAP_NEAREST) E(LINEAR_MIPMAP_NEAREST) E(NEAREST_MIPMAP_LINEAR)
  E(LINEAR_MIPMAP_LINEAR) E(REPEAT) E(CLAMP) E(CLAMP_TO_EDGE) E(CLAMP_TO_BORDER) E(MIRRORED_REPEAT)
  E(LEQUAL) E(GEQUAL) E(LESS) E(GREATER) E(EQUAL) E(NOTEQUAL) E(ALWAYS) E(NEVER) E(LUMINANCE)
  E(INTENSITY) E(ALPHA) E(NONE)
  fprintf(stderr, "unknown %s\n", s); exit(1);
}

static GLuint prog(const char *fs_src) {
  const char *vs_src = "#version 110\nvoid main(){ gl_Position = gl_Vertex; }\n";
  GLuint p = glCreateProgram();
  const char *srcs[2] = {vs_src, fs_src};
  GLenum kinds[2] = {GL_VERTEX_SHADER, GL_FRAGMENT_SHADER};
  for (int i = 0; i < 2; i++) {
    GLuint s = glCreateShader(kinds[i]);
    glShaderSource(s, 1, &srcs[i], NULL);
    glCompileShader(s);
    GLint ok; glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) { char log[2000]; glGetShaderInfoLog(s, 2000, NULL, log); fprintf(stderr, "%s\n%s", srcs[i], log); exit(1); }
    glAttachShader(p, s);
  }
  glLinkProgram(p);
  return p;
}

static float buf[64 * 64 * 4];

static void make_tex(const char *name, GLenum *target) {
  GLuint t; glGenTextures(1, &t);
  if (!strcmp(name, "grid4")) {
    *target = GL_TEXTURE_2D; glBindTexture(GL_TEXTURE_2D, t);
    for (int j = 0; j < 4; j++) for (int i = 0; i < 4; i++) {
      float *p = buf + 4 * (j * 4 + i); p[0] = i; p[1] = 10 * j; p[2] = i * j; p[3] = 1;
    }
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 4, 4, 0, GL_RGBA, GL_FLOAT, buf);
    float border[4] = {8, 0, 0, 1};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
  } else if (!strcmp(name, "chain64") || !strcmp(name, "ramp8")) {
    int ramp = name[0] == 'r';
    *target = GL_TEXTURE_2D; glBindTexture(GL_TEXTURE_2D, t);
    int size = ramp ? 8 : 64;
    for (int l = 0; (size >> l) >= 1; l++) {
      int s = size >> l;
      for (int j = 0; j < s; j++) for (int i = 0; i < s; i++) {
        float *p = buf + 4 * (j * s + i); p[0] = ramp ? 10 * l + i : l; p[1] = 0; p[2] = 0; p[3] = 1;
      }
      glTexImage2D(GL_TEXTURE_2D, l, GL_RGBA32F, s, s, 0, GL_RGBA, GL_FLOAT, buf);
    }
  } else if (!strcmp(name, "depth2")) {
    *target = GL_TEXTURE_2D; glBindTexture(GL_TEXTURE_2D, t);
    float d[4] = {0.2f, 0.4f, 0.6f, 0.8f};
    glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT32F, 2, 2, 0, GL_DEPTH_COMPONENT, GL_FLOAT, d);
  } else if (!strcmp(name, "line8")) {
    *target = GL_TEXTURE_1D; glBindTexture(GL_TEXTURE_1D, t);
    for (int l = 0; (8 >> l) >= 1; l++) {
      int s = 8 >> l;
      for (int i = 0; i < s; i++) { float *p = buf + 4 * i; p[0] = 10 * l + i; p[1] = 0; p[2] = 0; p[3] = 1; }
      glTexImage1D(GL_TEXTURE_1D, l, GL_RGBA32F, s, 0, GL_RGBA, GL_FLOAT, buf);
    }
    float border[4] = {8, 0, 0, 1};
    glTexParameterfv(GL_TEXTURE_1D, GL_TEXTURE_BORDER_COLOR, border);
  } else if (!strcmp(name, "vol4")) {
    *target = GL_TEXTURE_3D; glBindTexture(GL_TEXTURE_3D, t);
    for (int k = 0; k < 4; k++) for (int j = 0; j < 4; j++) for (int i = 0; i < 4; i++) {
      float *p = buf + 4 * ((k * 4 + j) * 4 + i); p[0] = i + 4 * j + 16 * k; p[1] = 0; p[2] = 0; p[3] = 1;
    }
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGBA32F, 4, 4, 4, 0, GL_RGBA, GL_FLOAT, buf);
    float border[4] = {100, 0, 0, 1};
    glTexParameterfv(GL_TEXTURE_3D, GL_TEXTURE_BORDER_COLOR, border);
  } else if (!strcmp(name, "lum2") || !strcmp(name, "alpha2") || !strcmp(name, "int2") || !strcmp(name, "la2")) {
    *target = GL_TEXTURE_2D; glBindTexture(GL_TEXTURE_2D, t);
    // Texel i + 2j has value 0.1 + 0.2 (i + 2j) in every channel the format keeps.
    for (int q = 0; q < 4; q++) { buf[2 * q] = 0.1f + 0.2f * q; buf[2 * q + 1] = 0.9f - 0.2f * q; }
    GLenum ifmt = name[0] == 'l' ? (name[1] == 'u' ? GL_LUMINANCE32F_ARB : GL_LUMINANCE_ALPHA32F_ARB)
                : name[0] == 'a' ? GL_ALPHA32F_ARB : GL_INTENSITY32F_ARB;
    GLenum efmt = name[0] == 'l' && name[1] == 'a' ? GL_LUMINANCE_ALPHA : GL_LUMINANCE;
    if (name[0] == 'a') efmt = GL_ALPHA;
    if (efmt != GL_LUMINANCE_ALPHA) for (int q = 0; q < 4; q++) buf[q] = 0.1f + 0.2f * q;
    glTexImage2D(GL_TEXTURE_2D, 0, ifmt, 2, 2, 0, efmt, GL_FLOAT, buf);
    float border[4] = {0.1f, 0.2f, 0.3f, 0.4f};
    glTexParameterfv(GL_TEXTURE_2D, GL_TEXTURE_BORDER_COLOR, border);
  } else if (!strcmp(name, "only64")) {
    // Only the base level: incomplete under a mipmap min filter (GL 2.1 §3.8.10).
    *target = GL_TEXTURE_2D; glBindTexture(GL_TEXTURE_2D, t);
    for (int q = 0; q < 64 * 64; q++) { buf[4*q] = 0.5f; buf[4*q+1] = 0.25f; buf[4*q+2] = 0.75f; buf[4*q+3] = 0.5f; }
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA32F, 64, 64, 0, GL_RGBA, GL_FLOAT, buf);
  } else if (!strcmp(name, "cube8")) {
    *target = GL_TEXTURE_CUBE_MAP; glBindTexture(GL_TEXTURE_CUBE_MAP, t);
    for (int f = 0; f < 6; f++) for (int l = 0; (8 >> l) >= 1; l++) {
      int s = 8 >> l;
      for (int j = 0; j < s; j++) for (int i = 0; i < s; i++) {
        float *p = buf + 4 * (j * s + i); p[0] = f; p[1] = l; p[2] = i; p[3] = j;
      }
      glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, l, GL_RGBA32F, s, s, 0, GL_RGBA, GL_FLOAT, buf);
    }
  } else if (!strcmp(name, "cube2")) {
    *target = GL_TEXTURE_CUBE_MAP; glBindTexture(GL_TEXTURE_CUBE_MAP, t);
    for (int f = 0; f < 6; f++) {
      for (int j = 0; j < 2; j++) for (int i = 0; i < 2; i++) {
        float *p = buf + 4 * (j * 2 + i); p[0] = f; p[1] = 0; p[2] = i; p[3] = j;
      }
      glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, GL_RGBA32F, 2, 2, 0, GL_RGBA, GL_FLOAT, buf);
    }
  }
}

int main(int argc, char **argv) {
  EGLDisplay dpy = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, NULL);
  EGLint maj, min;
  if (!eglInitialize(dpy, &maj, &min)) { fprintf(stderr, "egl init\n"); return 1; }
  eglBindAPI(EGL_OPENGL_API);
  EGLint ca[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0,
                 EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_COMPATIBILITY_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, ca);
  if (!ctx || !eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) { fprintf(stderr, "ctx\n"); return 1; }
  fprintf(stderr, "%s | %s\n", glGetString(GL_RENDERER), glGetString(GL_VERSION));
  GLuint fbo, rb; glGenFramebuffers(1, &fbo); glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &rb); glBindRenderbuffer(GL_RENDERBUFFER, rb);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA32F, 2, 2);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb);
  glClampColor(GL_CLAMP_FRAGMENT_COLOR, GL_FALSE);
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);

  GLuint p2_lod = prog("#version 130\nuniform sampler2D t; uniform vec3 c; uniform float l;\n"
                       "void main(){ gl_FragColor = textureLod(t, c.xy, l); }\n");
  GLuint p2_quad = prog("#version 110\nuniform sampler2D t; uniform vec3 c; uniform float l;\n"
                        "void main(){ gl_FragColor = texture2D(t, c.xy + (gl_FragCoord.xy - 0.5) * l); }\n");
  GLuint pshadow = prog("#version 110\nuniform sampler2DShadow t; uniform vec3 c; uniform float l;\n"
                        "void main(){ gl_FragColor = shadow2D(t, c); }\n");
  GLuint p2_mag = prog("#version 110\nuniform sampler2D t; uniform vec3 c; uniform float l;\n"
                       "void main(){ gl_FragColor = texture2D(t, c.xy); }\n");
  GLuint p1_lod = prog("#version 130\nuniform sampler1D t; uniform vec3 c; uniform float l;\n"
                       "void main(){ gl_FragColor = textureLod(t, c.x, l); }\n");
  GLuint p1_quad = prog("#version 110\nuniform sampler1D t; uniform vec3 c; uniform float l;\n"
                        "void main(){ gl_FragColor = texture1D(t, c.x + (gl_FragCoord.x - 0.5) * l); }\n");
  GLuint p3_mag = prog("#version 110\nuniform sampler3D t; uniform vec3 c; uniform float l;\n"
                       "void main(){ gl_FragColor = texture3D(t, c); }\n");
  GLuint pcube_quad = prog("#version 110\nuniform samplerCube t; uniform vec3 c; uniform float l;\n"
                       "void main(){ gl_FragColor = textureCube(t, vec3(c.xy + (gl_FragCoord.xy - 0.5) * l, c.z)); }\n");
  GLuint pcube = prog("#version 110\nuniform samplerCube t; uniform vec3 c; uniform float l;\n"
                      "void main(){ gl_FragColor = textureCube(t, c); }\n");
  char line[512];
  while (fgets(line, sizeof line, stdin)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    char tex[32], mn[64], mg[64], wr[64], lod[32], func[32] = "", mode[32] = "";
    float s, t, r;
    int n = sscanf(line, "%31s %63s %63s %63s %31s %f %f %f %31s %31s", tex, mn, mg, wr, lod, &s, &t, &r, func, mode);
    if (n < 8) continue;
    GLenum target;
    make_tex(tex, &target);
    // Optional key=value tokens after r: base, max (levels), minlod, maxlod, bias (object
    // TEXTURE_LOD_BIAS), ubias (unit TEXTURE_LOD_BIAS).
    glTexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, 0);
    {
      char copy[512]; strcpy(copy, line);
      for (char *tok = strtok(copy, " \n"); tok; tok = strtok(NULL, " \n")) {
        float v; 
        if (sscanf(tok, "base=%f", &v) == 1) glTexParameteri(target, GL_TEXTURE_BASE_LEVEL, (int)v);
        if (sscanf(tok, "max=%f", &v) == 1) glTexParameteri(target, GL_TEXTURE_MAX_LEVEL, (int)v);
        if (sscanf(tok, "minlod=%f", &v) == 1) glTexParameterf(target, GL_TEXTURE_MIN_LOD, v);
        if (sscanf(tok, "maxlod=%f", &v) == 1) glTexParameterf(target, GL_TEXTURE_MAX_LOD, v);
        if (sscanf(tok, "bias=%f", &v) == 1) glTexParameterf(target, GL_TEXTURE_LOD_BIAS, v);
        if (sscanf(tok, "ubias=%f", &v) == 1) glTexEnvf(GL_TEXTURE_FILTER_CONTROL, GL_TEXTURE_LOD_BIAS, v);
      }
    }
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, en(mn));
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, en(mg));
    glTexParameteri(target, GL_TEXTURE_WRAP_S, en(wr));
    glTexParameteri(target, GL_TEXTURE_WRAP_T, en(wr));
    glTexParameteri(target, GL_TEXTURE_WRAP_R, en(wr));
    GLuint p;
    float l = 0;
    int quad = 0;
    int size = !strcmp(tex, "ramp8") || !strcmp(tex, "line8") ? 8 : 64;
    if (!strcmp(func, "") || strchr(func, '=')) func[0] = 0;
    if (target == GL_TEXTURE_1D) {
      if (lod[0] == 'q') { p = p1_quad; quad = 1; l = atof(lod + 1) / size; }
      else { p = p1_lod; l = atof(lod); }
    } else if (target == GL_TEXTURE_3D) p = p3_mag;
    else if (func[0]) {
      p = pshadow;
      if (strcmp(func, "NONE")) {
        glTexParameteri(target, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_R_TO_TEXTURE);
        glTexParameteri(target, GL_TEXTURE_COMPARE_FUNC, en(func));
      }
      glTexParameteri(target, GL_DEPTH_TEXTURE_MODE, en(mode));
    } else if (target == GL_TEXTURE_CUBE_MAP && lod[0] == 'q') { p = pcube_quad; quad = 1; l = atof(lod + 1) / 8; }
    else if (target == GL_TEXTURE_CUBE_MAP) p = pcube;
    else if (lod[0] == 'q') { p = p2_quad; quad = 1; l = atof(lod + 1) / size; }
    else if (!strcmp(lod, "mag")) p = p2_mag;
    else { p = p2_lod; l = atof(lod); }
    glUseProgram(p);
    glUniform1i(glGetUniformLocation(p, "t"), 0);
    glUniform3f(glGetUniformLocation(p, "c"), s, t, r);
    glUniform1f(glGetUniformLocation(p, "l"), l);
    glViewport(0, 0, 2, 2);
    glClearColor(-1, -1, -1, -1); glClear(GL_COLOR_BUFFER_BIT);
    glBegin(GL_QUADS); glVertex2f(-1, -1); glVertex2f(1, -1); glVertex2f(1, 1); glVertex2f(-1, 1); glEnd();
    float px[16];
    glReadPixels(0, 0, 2, 2, GL_RGBA, GL_FLOAT, px);
    line[strcspn(line, "\n")] = 0;
    printf("%-70s |", line);
    for (int k = 0; k < (quad ? 4 : 1); k++) printf(" %.5f %.5f %.5f %.5f%s", px[4*k], px[4*k+1], px[4*k+2], px[4*k+3], quad ? " ;" : "");
    printf("\n");
    GLenum e = glGetError(); if (e) fprintf(stderr, "GL error %x on %s\n", e, line);
  }
  return 0;
}
