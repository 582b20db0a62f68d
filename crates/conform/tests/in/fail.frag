/* [config]
 * expect_result: fail
 * glsl_version: 1.10
 * [end config]
 *
 * GLSL 1.10 §4.1.10: no implicit int -> float conversion.
 */
void main() { float f = 1; gl_FragColor = vec4(f); }
