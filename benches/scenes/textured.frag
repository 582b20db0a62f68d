#version 110

// uv in [0, 1] repeated 8 times: 512 texels x 8 over 1024 pixels = minification by 4 (LOD 2).
uniform sampler2D tex;
varying vec2 uv;

void main() {
    gl_FragColor = texture2D(tex, uv * 8.0);
}
