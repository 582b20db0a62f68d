uniform sampler2D texJour, texNuit;

varying vec2 texCoord;
varying vec3 normal;
varying vec3 L;

void main() {
    vec4 couleurNuit, couleurJour;
    vec3 normal2, L2;
    normal2=normalize(normal);
    L2=normalize(L);
    float eclaire=dot(L2, normal2);

    // eclaire=-1 : completement nuit
    // eclaire=1 : completement jour
    eclaire=(eclaire+1.0)/2.0; // intervalle [0,1]

    couleurNuit=texture2D(texNuit, texCoord);
    couleurJour=texture2D(texJour, texCoord);

    // mélange texture jour+nuit (mélange trop étendu ici)
    gl_FragColor = couleurJour*(1-eclaire)+couleurNuit*eclaire;
}
