#version 110

// Shader complété par vitrail (voir phong.vert) : éclairement diffus + spéculaire calculé
// en chaque pixel avec les vecteurs N, L, V interpolés, renormalisés ici.
// Couleur = Kd (N.L) + Ks (V.R)^s, R symétrique de L par rapport à N.

varying vec3 N,L,V;

void main() {
    vec3 N2,L2,V2,R;
    float intensiteDiffus, intensiteSpeculaire;

    N2=normalize(N);
    L2=normalize(L);
    V2=normalize(V);

    R=reflect(-L2,N2);

    intensiteDiffus=max(dot(N2,L2),0.0);
    intensiteSpeculaire=pow(max(dot(V2,R),0.0),gl_FrontMaterial.shininess);

    gl_FragColor=intensiteDiffus*gl_FrontMaterial.diffuse*gl_LightSource[0].diffuse
                +intensiteSpeculaire*gl_FrontMaterial.specular*gl_LightSource[0].specular;
}
