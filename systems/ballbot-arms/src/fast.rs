//! Closed-form Γ for the ballbot with arms: a fast path for the planner's hot loop.
//!
//! The unactuated rows below were derived with sympy from the same body description as
//! `BallbotArms::for_each_body` (Lagrange's equations of ball, body and both arms, reduced
//! modulo sin² + cos² = 1) and printed as Rust by `tools/derive_gamma.py`
//! (`python3 tools/derive_gamma.py`; sympy 1.14). They are not edited by hand. The conformance
//! kit (`gamma_equals_the_derived_one`) checks this Γ against the one the core derives by AD, in
//! value and in its derivatives.

// Generated code: lints about its shape do not apply.
#![allow(clippy::all, unused_variables)]

use nalgebra::{SVector, Vector2};
use shapeplan_core::{ModelError, Scalar, engine, lit, singular};

/// Γ(q_s, q̇_s, q̈_s) (Eq. 9) for `q_s = [α_lx, α_ly, α_rx, α_ry, φx, φy]`.
pub(crate) fn gamma<S: Scalar>(
    p: &crate::Params,
    qs: &SVector<S, 6>,
    qsd: &SVector<S, 6>,
    qsdd: &SVector<S, 6>,
) -> Result<SVector<S, 2>, ModelError> {
    let k = |x: f64| lit::<S>(x);
    let (b, a) = (&p.body, &p.arms);
    let (r_w, m_w, i_w, m_b, l_b) = (k(b.r_w), k(b.m_w), k(b.i_w), k(b.m_b), k(b.l_b));
    let (ixx, iyy, izz, g) = (k(b.ixx_b), k(b.iyy_b), k(b.izz_b), k(p.g));
    let (m_a, l_a, d_ay, d_az) = (k(a.m_a), k(a.l_a), k(a.d_ay), k(a.d_az));
    let (ixx_a, iyy_a, izz_a) = (k(a.ixx_a), k(a.iyy_a), k(a.izz_a));
    // s_i, c_i, d_i: sine, cosine and rate of q[i] (q = [θx, θy, α_lx, α_ly, α_rx, α_ry, φx, φy]).
    let (s2, c2) = qs[0].sin_cos();
    let (s3, c3) = qs[1].sin_cos();
    let (s4, c4) = qs[2].sin_cos();
    let (s5, c5) = qs[3].sin_cos();
    let (s6, c6) = qs[4].sin_cos();
    let (s7, c7) = qs[5].sin_cos();
    let (d2, d3, d4, d5, d6, d7) = (qsd[0], qsd[1], qsd[2], qsd[3], qsd[4], qsd[5]);
    // Generated: row r (φx, φy) coefficient of q̈[k] is m{r}_{k}; m{r}_h the rest.
    let x0 = l_a * m_a;
    let x1 = c6 * x0;
    let x2 = s2 * x1;
    let x3 = s4 * x1;
    let x4 = s6 * x0;
    let x5 = c2 * c3;
    let x6 = x4 * x5;
    let x7 = c4 * c5;
    let x8 = x4 * x7;
    let x9 = l_b * m_b;
    let x10 = k(2.0) * m_a;
    let x11 = d_az * x10;
    let x12 = x11 + x9;
    let x13 = s6 * x12;
    let x14 = r_w * s7;
    let x15 = c6 * r_w;
    let x16 = x12 * x15;
    let x17 = r_w * x4;
    let x18 = s2 * x17;
    let x19 = s4 * x17;
    let x20 = (r_w).powi(2);
    let x21 = i_w + m_b * x20 + m_w * x20 + x10 * x20;
    let x22 = d_az * x0;
    let x23 = d_ay * x0;
    let x24 = s2 * x23;
    let x25 = x0 * x15;
    let x26 = (l_a).powi(2) * m_a;
    let x27 = ixx_a + x26;
    let x28 = iyy_a - izz_a;
    let x29 = x26 + x28;
    let x30 = s2 * x29;
    let x31 = c2 * s3;
    let x32 = s4 * x23;
    let x33 = s4 * x29;
    let x34 = c4 * s5;
    let x35 = (l_b).powi(2);
    let x36 = (c2).powi(2);
    let x37 = -x29;
    let x38 = x36 * x37;
    let x39 = (c3).powi(2);
    let x40 = ixx_a - iyy_a;
    let x41 = x39 * x40;
    let x42 = (c4).powi(2);
    let x43 = x37 * x42;
    let x44 = (c5).powi(2);
    let x45 = x40 * x44;
    let x46 = (d_az).powi(2);
    let x47 = x29 * x36;
    let x48 = x39 * x47;
    let x49 = x29 * x42;
    let x50 = x44 * x49;
    let x51 = k(2.0) * x16;
    let x52 = l_a * x11;
    let x53 = x5 * x52;
    let x54 = x52 * x7;
    let x55 = s2 * s6;
    let x56 = l_a * x10;
    let x57 = r_w * x56;
    let x58 = x55 * x57;
    let x59 = s4 * s6;
    let x60 = x57 * x59;
    let x61 = x15 * x56;
    let x62 = x5 * x61;
    let x63 = x61 * x7;
    let x64 = k(2.0) * x26;
    let x65 = (d_ay).powi(2) * x10 + x64;
    let x66 = d_ay * x56;
    let x67 = s4 * x66;
    let x68 = s2 * x66;
    let x69 = x21 - x67 + x68;
    let x70 = c6 * x31;
    let x71 = x14 * x2;
    let x72 = x14 * x3;
    let x73 = s6 * x22;
    let x74 = c6 * x34;
    let x75 = s6 * x40;
    let x76 = c3 * s3;
    let x77 = c5 * s5;
    let x78 = x30 * x70;
    let x79 = x33 * x74;
    let x80 = x47 * x76;
    let x81 = x49 * x77;
    let x82 = s6 * x80 + s6 * x81 - x13 * x14 + x14 * x6 + x14 * x8 + x23 * x70
        - x23 * x74
        - x31 * x73
        - x34 * x73
        + x71
        + x72
        + x75 * x76
        + x75 * x77
        + x78
        + x79;
    let x83 = c7 * g;
    let x84 = d2 * d6;
    let x85 = c2 * x84;
    let x86 = d4 * d6;
    let x87 = c4 * x86;
    let x88 = d6 * s6;
    let x89 = x57 * x88;
    let x90 = c2 * d2;
    let x91 = d6 * x52;
    let x92 = d3 * x31;
    let x93 = s2 * x52;
    let x94 = c3 * x84;
    let x95 = c4 * d4;
    let x96 = d5 * x34;
    let x97 = s4 * x52;
    let x98 = c5 * x86;
    let x99 = d2 * d3;
    let x100 = s3 * x68;
    let x101 = d4 * d5;
    let x102 = s5 * x67;
    let x103 = c6 * d7;
    let x104 = d3 * x103;
    let x105 = x5 * x66;
    let x106 = d6 * x56;
    let x107 = d3 * r_w;
    let x108 = x107 * x70;
    let x109 = s2 * x61;
    let x110 = d5 * x103;
    let x111 = x66 * x7;
    let x112 = d5 * r_w;
    let x113 = x112 * x74;
    let x114 = s4 * x61;
    let x115 = d2 * x103;
    let x116 = d4 * x103;
    let x117 = -x40;
    let x118 = d6 * x117;
    let x119 = k(2.0) * d3;
    let x120 = x119 * x76;
    let x121 = k(2.0) * d5;
    let x122 = x121 * x77;
    let x123 = (d7).powi(2);
    let x124 = s6 * x123;
    let x125 = c6 * x124;
    let x126 = (d2).powi(2);
    let x127 = (d4).powi(2);
    let x128 = (c6).powi(2);
    let x129 = x123 * x128;
    let x130 = d7 * s6;
    let x131 = x119 * x41;
    let x132 = x121 * x45;
    let x133 = (d6).powi(2);
    let x134 = x129 * x66;
    let x135 = k(2.0) * x30;
    let x136 = k(2.0) * x33;
    let x137 = -d7 * d_az;
    let x138 = d2 * x56;
    let x139 = d4 * x56;
    let x140 = ixx_a + x28 + x64;
    let x141 = -x140;
    let x142 = s3 * x141;
    let x143 = s5 * x141;
    let x144 = k(2.0) * s3;
    let x145 = k(2.0) * s5;
    let x146 = -x123;
    let x147 = (d3).powi(2);
    let x148 = x126 + x147;
    let x149 = x23 * x5;
    let x150 = x135 * x5;
    let x151 = x136 * x7;
    let x152 = c6 * x47;
    let x153 = c6 * x49;
    let x154 = d2 * d7;
    let x155 = d4 * d7;
    let x156 = k(2.0) * x37;
    let x157 = s2 * x156;
    let x158 = x157 * x39;
    let x159 = x120 * x38;
    let x160 = (d5).powi(2);
    let x161 = x127 + x160;
    let x162 = x23 * x7;
    let x163 = s4 * x156;
    let x164 = x163 * x44;
    let x165 = x122 * x43;
    let x166 = s6 * x37;
    let x167 = k(2.0) * x166;
    let x168 = c3 * x31;
    let x169 = s2 * x154;
    let x170 = c5 * x34;
    let x171 = s4 * x155;
    let x172 = x119 * x130;
    let x173 = x121 * x130;
    let x174 = d7 * d_az;
    let x175 = k(2.0) * x174;
    let x176 = r_w * x133;
    let x177 = r_w * x126;
    let x178 = r_w * x147 + x177;
    let x179 = x176 + x178;
    let x180 = r_w * x127;
    let x181 = r_w * x160 + x180;
    let x182 = x176 + x181;
    let x183 = k(2.0) * ixx_a + izz + x65;
    let x184 = -iyy - k(2.0) * izz_a + x183 - k(2.0) * m_a * x46 - m_b * x35;
    let x185 = -x184;
    let x186 = -iyy_a * x123 + izz_a * x123 - x123 * x26;
    let x187 = iyy_a * x147 - izz_a * x147 + x147 * x26;
    let x188 = s2 * x5;
    let x189 = iyy_a * x160 - izz_a * x160 + x160 * x26;
    let x190 = s4 * x7;
    let x191 = d3 * ixx_a;
    let x192 = d5 * ixx_a;
    let x193 = x11 * x176 + x176 * x9;
    let x194 = x0 * x14;
    let x195 = x14 * x4;
    let x196 = s2 * s3;
    let x197 = c7 * x0;
    let x198 = r_w * x197;
    let x199 = s6 * x27;
    let x200 = c6 * izz_a;
    let x201 = d_az * x1;
    let x202 = x1 * x14;
    let x203 = x166 * x188;
    let x204 = s4 * s5;
    let x205 = x166 * x190;
    let x206 = x117 * x39;
    let x207 = x117 * x44;
    let x208 = x38 * x39;
    let x209 = x43 * x44;
    let x210 = k(2.0) * c6;
    let x211 = x14 * x56;
    let x212 = c6 * x52;
    let x213 = c6 * s6;
    let x214 = c2 * x154;
    let x215 = x214 * x66;
    let x216 = c4 * x155;
    let x217 = x216 * x66;
    let x218 = d6 * x174;
    let x219 = s2 * x56;
    let x220 = s4 * x218;
    let x221 = d6 * d7;
    let x222 = d7 * x5;
    let x223 = s7 * x56;
    let x224 = x107 * x223;
    let x225 = c6 * x211;
    let x226 = x174 * x56;
    let x227 = c7 * x130 * x57;
    let x228 = c3 * x99;
    let x229 = c3 * c7;
    let x230 = d2 * x219;
    let x231 = s6 * x68;
    let x232 = x112 * x223;
    let x233 = d7 * x7;
    let x234 = c4 * c6;
    let x235 = c5 * x101;
    let x236 = c5 * s4;
    let x237 = x112 * x139;
    let x238 = s6 * x67;
    let x239 = c7 * x221;
    let x240 = x103 * x88;
    let x241 = k(4.0) * x240;
    let x242 = x40 * x76;
    let x243 = d7 * x119;
    let x244 = x40 * x77;
    let x245 = d7 * x121;
    let x246 = c6 * (izz_a + x40);
    let x247 = s3 * x84;
    let x248 = s5 * x86;
    let x249 = k(4.0) * x128;
    let x250 = x0 * x249;
    let x251 = k(4.0) * x1 * x174 * x88;
    let x252 = c7 * x89;
    let x253 = c7 * d7 * x56;
    let x254 = x130 * x66;
    let x255 = c3 * x115;
    let x256 = d2 * x88;
    let x257 = c5 * x116;
    let x258 = d4 * x88;
    let x259 = c6 * s7;
    let x260 = c6 * x133;
    let x261 = x221 * x249;
    let x262 = x128 * x226;
    let x263 = x128 * x174;
    let x264 = d7 * x128;
    let x265 = x117 * x264;
    let x266 = k(2.0) * x240;
    let x267 = s6 * x140;
    let x268 = k(2.0) * s6;
    let x269 = x268 * x29;
    let x270 = c2 * x157;
    let x271 = x119 * x88;
    let x272 = x121 * x88;
    let x273 = -x133;
    let x274 = x31 * (x148 + x273);
    let x275 = s6 * x23;
    let x276 = x161 + x273;
    let x277 = x128 * x216;
    let x278 = x261 * x37;
    let x279 = k(4.0) * s6;
    let x280 = r_w * x123;
    let x281 = g + x280;
    let x282 = x176 + x281;
    let x283 = s7 * x4;
    let x284 = x0 * x259;
    let x285 = -iyy_a * x133 + izz_a * x133 - x133 * x26;
    let m0_0 = x14 * (-x13 + x2 + x3 + x6 + x8);
    let m0_1 =
        c2 * c3 * c6 * l_a * m_a * r_w + c4 * c5 * c6 * l_a * m_a * r_w - x16 - x18 - x19 - x21;
    let m0_2 = -c2 * x22 - c2 * x25 + c3 * x18 + c3 * x24 + c3 * x27;
    let m0_3 = x31 * (x17 + x23 + x30);
    let m0_4 = -c4 * x22 - c4 * x25 + c5 * l_a * m_a * r_w * s4 * s6 + c5 * x27 - c5 * x32;
    let m0_5 = x34 * (x17 - x23 + x33);
    let m0_6 =
        ixx + k(2.0) * iyy_a + x38 + x41 + x43 + x45 + x48 + x50 + x51 - x53 - x54 + x58 + x60
            - x62
            - x63
            + x65
            + x69
            + m_b * x35
            + x10 * x46;
    let m0_7 = x82;
    let m0_h = d6 * x159
        + d6 * x165
        + s2 * x22 * (x123 + x126)
        + s2 * x25 * (x126 + x133)
        + s3 * x138 * x55 * (-x107 - x137)
        + s4 * x22 * (x123 + x127)
        + s4 * x25 * (x127 + x133)
        + s5 * x139 * x59 * (-x112 - x137)
        + s6 * (d3 * d7 * iyy_a + d3 * d7 * izz_a + d5 * d7 * iyy_a + d5 * d7 * izz_a
            - d7 * x191
            - d7 * x192
            - x193)
        - x100 * x115
        - x100 * x99
        + x101 * x102
        + x101 * x143
        + x101 * x145 * x49
        + x102 * x116
        + x104 * x105
        + x104 * x150
        + x106 * x108
        + x106 * x113
        + x109 * x94
        - x110 * x111
        + x110 * x151
        + x114 * x98
        + x115 * x142
        + x116 * x143
        + x118 * x120
        + x118 * x122
        + x124 * x152
        + x124 * x153
        + x125 * x185
        + x125 * x41
        + x125 * x45
        + x125 * x48
        + x125 * x50
        - x125 * x53
        - x125 * x54
        + x125 * x67
        - x125 * x68
        + x129 * x150
        + x129 * x151
        - x129 * x93
        - x129 * x97
        - x13 * x83
        + x130 * x131
        + x130 * x132
        + x134 * x5
        - x134 * x7
        + x135 * x85
        + x136 * x87
        + x142 * x99
        + x144 * x152 * x154
        + x144 * x47 * x99
        + x145 * x153 * x155
        + x149 * (x146 + x148)
        + x158 * x85
        + x162 * (-x146 - x161)
        + x164 * x87
        + x167 * x168 * x169
        + x167 * x170 * x171
        + x172 * x48
        + x173 * x50
        + x188 * (x186 + x187)
        + x190 * (x186 + x189)
        + x2 * x83
        + x3 * x83
        + x6 * x83
        + x6 * (-d3 * x175 + x179)
        + x66 * x85
        - x66 * x87
        + x8 * x83
        + x8 * (-d5 * x175 + x182)
        + x89 * x90
        + x89 * x95
        + x91 * x92
        + x91 * x96
        + x93 * x94
        + x97 * x98;
    let m1_0 = c7 * x16 + c7 * x18 + c7 * x19 - c7 * x25 * x5 - c7 * x25 * x7
        + x194 * x31
        + x194 * x34
        + x21;
    let m1_1 = k(0.0);
    let m1_2 = c2 * x195 + c3 * x71 + d_az * s3 * x2 + s3 * s6 * x24 + s3 * x199 + x196 * x198;
    let m1_3 = -s6 * x149 + x152 - x198 * x5 + x200 - x201 * x5 + x202 * x31 + x203;
    let m1_4 = c4 * x195 + c5 * x72 + d_az * s5 * x3 - s5 * s6 * x32 + s5 * x199 + x198 * x204;
    let m1_5 = s6 * x162 + x153 - x198 * x7 + x200 - x201 * x7 + x202 * x34 + x205;
    let m1_6 = x82;
    let m1_7 = c7 * x51 + c7 * x58 + c7 * x60 - c7 * x62 - c7 * x63 - x105 * x213
        + x111 * x213
        + x128 * x185
        + x128 * x41
        + x128 * x45
        + x128 * x47
        + x128 * x48
        + x128 * x49
        + x128 * x50
        - x128 * x53
        - x128 * x54
        + x128 * x67
        - x128 * x68
        + x183
        + x203 * x210
        + x205 * x210
        + x206
        + x207
        + x208
        + x209
        + x211 * x31
        + x211 * x34
        + x212 * x55
        + x212 * x59
        + x69;
    let m1_h = -c3 * s2 * x211 * x256
        + c3 * x230 * x263
        + c5 * c7 * x171 * x61
        + c6 * x228 * x93
        + c6 * x235 * x97
        + c6 * x270 * x99
        + c7 * x236 * x237
        + d3 * x254 * x70
        - d5 * x254 * x74
        - k(2.0) * r_w * x13 * x239
        + s2 * x218 * x250
        - s2 * x283 * (x177 + x282)
        - s4 * x283 * (x180 + x282)
        + s6 * x139 * x174 * x234
        + x101 * x163 * x234
        + x105 * x221
        - x107 * x138 * x196 * x259
        + x107 * x229 * x230
        + x108 * x253
        + x109 * x239
        - x111 * x221
        + x113 * x253
        + x114 * x239
        + x120 * x265
        + x122 * x265
        + x128 * x154 * x270
        + x128 * x158 * x214
        - x128 * x215
        + x128 * x217
        + x131 * x88
        + x132 * x88
        + x133 * x152 * x76
        + x133 * x153 * x77
        + x135 * x214 * x39
        + x136 * x216 * x44
        + x139 * x236 * x263
        - x149 * x261
        + x150 * x221
        + x151 * x221
        + k(2.0) * x152 * x247
        + k(2.0) * x153 * x248
        - x154 * x196 * x211
        - x155 * x204 * x211
        + x157 * x168 * x256
        + x159 * x264
        + x162 * x261
        + x163 * x170 * x258
        + x163 * x277
        + x164 * x277
        + x165 * x264
        + x169 * x229 * x61
        + x172 * x78
        + x173 * x79
        + x184 * x266
        + x188 * x278
        + x190 * x278
        + x197 * x31 * (x178 + x281)
        + x197 * x34 * (x181 + x281)
        + x201 * x274
        + x201 * x276 * x34
        - x204 * x237 * x259
        + x206 * x266
        + x207 * x266
        + x208 * x266
        + x209 * x266
        - x211 * x236 * x258
        + x213 * x226 * x90
        + x215
        - x217
        - x218 * x219
        + x220 * x250
        - x220 * x56
        + x222 * x224
        + x222 * x252
        - x224 * x31 * x88
        + x225 * x85
        + x225 * x87
        + x227 * x90
        + x227 * x95
        + x228 * x231
        + x228 * x267
        + x228 * x268 * x38
        + x231 * x255
        + x232 * x233
        - x232 * x34 * x88
        + x233 * x252
        - x235 * x238
        + x235 * x267
        + x235 * x268 * x43
        - x238 * x257
        + x24 * x241
        - x241 * x32
        + x242 * x243
        + x242 * x260
        + x243 * x80
        + x244 * x245
        + x244 * x260
        + x245 * x81
        + x246 * x247
        + x246 * x248
        + x251 * x5
        + x251 * x7
        + x255 * x269
        + x255 * x279 * x38
        + x257 * x269
        + x257 * x279 * x43
        - x259 * (g * x11 + g * x9 + x11 * x280 + x193 + x280 * x9)
        + x262 * x92
        + x262 * x96
        + x266 * x38
        + x266 * x43
        + x271 * x38
        + x271 * x48
        + x272 * x43
        + x272 * x50
        + x274 * x275
        - x275 * x276 * x34
        + x284 * x5 * (x179 + x281)
        + x284 * x7 * (x182 + x281)
        + x31 * x55 * (x187 + x285)
        + x34 * x59 * (x189 + x285)
        + x88 * (d3 * iyy_a - d3 * izz_a + d5 * iyy_a - d5 * izz_a - x191 - x192);
    // Γ = −M_sux⁻¹ (M_sus q̈_s + h), written out (cheaper than nalgebra's generic small products
    // on dual numbers).
    let row0 = [m0_2, m0_3, m0_4, m0_5, m0_6, m0_7];
    let row1 = [m1_2, m1_3, m1_4, m1_5, m1_6, m1_7];
    let (mut b0, mut b1) = (-m0_h, -m1_h);
    for i in 0..6 {
        b0 -= row0[i] * qsdd[i];
        b1 -= row1[i] * qsdd[i];
    }
    let [x0, x1] =
        engine::solve2([[m0_0, m0_1], [m1_0, m1_1]], [b0, b1]).ok_or_else(|| singular(qs))?;
    Ok(Vector2::new(x0, x1))
}
