#version 110

void main() {
    gl_FragColor = vec4(gl_FragCoord.x / 1024.0, gl_FragCoord.y / 768.0, 0.5, 1.0);
}
