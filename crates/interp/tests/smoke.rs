mod common;
use common::*;
use vitrail_kernel::IoKind;

#[test]
fn smoke_vertex_scale() {
    let src = "#version 450
layout(binding=1) uniform float facteur;
layout(location=0) in vec4 pos;
layout(location=16) out vec4 v;
void main() { gl_Position = vec4(pos.xyz * facteur, 1.0); v = pos + vec4(1.0); }";
    let k = vs(src, &arena(&[(1, 0)]));
    let mut env = Env::default();
    env.put_f32(0, &[2.0]);
    let inputs: Vec<[f32; 4]> = (0..5).map(|i| [i as f32, 1.0, -1.0, 1.0]).collect();
    let out = run_vs(&*k, &env, &[(IoKind::Location(0), inputs)], 5).unwrap();
    for l in 0..5 {
        assert_eq!(
            out.get(IoKind::Position)[l],
            [2.0 * l as f32, 2.0, -2.0, 1.0]
        );
        assert_eq!(
            out.get(IoKind::Location(16))[l],
            [l as f32 + 1.0, 2.0, 0.0, 2.0]
        );
    }
}
