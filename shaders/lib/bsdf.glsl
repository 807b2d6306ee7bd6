// The specular lobes the photon mapper models exactly: perfect mirror and smooth
// dielectric (Fresnel-weighted reflection or refraction).
#ifndef PF_LIB_BSDF_GLSL
#define PF_LIB_BSDF_GLSL

// Unpolarised Fresnel reflectance of a smooth dielectric. cosI > 0 is the cosine on
// the incident side, eta = etaIncident / etaTransmitted. Returns 1 on total internal
// reflection, with cosT set to 0.
float fresnelDielectric(float cosI, float eta, out float cosT) {
    float sin2T = eta * eta * max(0.0, 1.0 - cosI * cosI);
    if (sin2T >= 1.0) {
        cosT = 0.0;
        return 1.0;
    }
    cosT = sqrt(1.0 - sin2T);
    float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
    float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
    return 0.5 * (rs * rs + rp * rp);
}

// Refracted direction of unit d through a surface with unit normal n facing d's origin.
vec3 refractDirection(vec3 d, vec3 n, float eta, float cosI, float cosT) {
    return normalize(eta * d + (eta * cosI - cosT) * n);
}

// Mirror direction; falls back to the geometric normal when the shading normal would
// send the ray below the surface.
vec3 reflectDirection(vec3 d, vec3 shadingNormal, vec3 geometricNormal) {
    vec3 r = reflect(d, shadingNormal);
    if (dot(r, geometricNormal) <= 0.0) r = reflect(d, geometricNormal);
    return r;
}

#endif
